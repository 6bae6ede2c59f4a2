# Registration methods. Follows the layout of an ITK remote module: public headers (ITK-style filters and the
# project's registration functions) in include/, their sources in src/, tests in test/.
add_library(URAFTRegistration STATIC
  src/uraftDemonsRegistration.cxx)
target_include_directories(URAFTRegistration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTRegistration PUBLIC URAFTCommon ${ITK_LIBRARIES})
uraft_target_warnings(URAFTRegistration)

if(BUILD_TESTING)
  set(URAFTRegistrationTests_SOURCES
    test/uraftDemonsRegistrationTest.cxx)
  uraft_add_gtest(URAFTRegistrationTests
    SOURCES ${URAFTRegistrationTests_SOURCES}
    LIBRARIES URAFTRegistration URAFTMetrics)
endif()
