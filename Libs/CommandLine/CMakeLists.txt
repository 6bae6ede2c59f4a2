# The XML-driven command-line layer of every module: description parsing, argument parsing, --help,
# Slicer progress reporting. Depends on pugixml and on the atomic outputs.
add_library(URAFTCommandLine STATIC
  src/uraftArguments.cxx
  src/uraftModuleDescription.cxx
  src/uraftParameterValue.cxx
  src/uraftParseArguments.cxx
  src/uraftProgressReporter.cxx
  src/uraftRunModule.cxx
  src/uraftText.cxx
  src/uraftUsage.cxx)
target_include_directories(URAFTCommandLine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(URAFTCommandLine PUBLIC URAFTAtomicOutput PRIVATE pugixml::pugixml)
uraft_target_warnings(URAFTCommandLine)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTCommandLineTests
    SOURCES
      test/uraftModuleDescriptionTest.cxx
      test/uraftParseArgumentsTest.cxx
      test/uraftRunModuleTest.cxx
      test/uraftProgressReporterTest.cxx
    LIBRARIES URAFTCommandLine)
  target_include_directories(URAFTCommandLineTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test ${PROJECT_SOURCE_DIR}/Libs/Common/test)
endif()
