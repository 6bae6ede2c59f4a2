# What the command-line modules share beyond Libs/CommandLine: the U-RAFT settings and the registration method's
# settings read from a module's arguments.
add_library(URAFTModuleSettings STATIC uraftRegistrationMethodArguments.cxx uraftURAFTSettingsArguments.cxx)
target_include_directories(URAFTModuleSettings PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(URAFTModuleSettings PUBLIC URAFTCommandLine URAFTRegistrationLib)
uraft_target_warnings(URAFTModuleSettings)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTModuleSettingsTests
    SOURCES test/uraftRegistrationMethodArgumentsTest.cxx test/uraftURAFTSettingsArgumentsTest.cxx
    LIBRARIES URAFTModuleSettings)
endif()
