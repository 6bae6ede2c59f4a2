# Tests across modules and libraries: a Slicer-like host that runs every command-line module found in
# <build>/bin from its XML description, and the file formats of the image and sequence I/O.

# ---- The host: module discovery, command lines from descriptions, process runs, the progress protocol
add_library(URAFTSlicerHost STATIC SlicerHost/uraftSlicerHost.cxx)
target_include_directories(URAFTSlicerHost PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/SlicerHost)
target_link_libraries(URAFTSlicerHost PUBLIC URAFTCommandLine)
uraft_target_warnings(URAFTSlicerHost)

uraft_add_gtest(URAFTSlicerHostUnitTests
  SOURCES SlicerHost/uraftSlicerHostTest.cxx
  LIBRARIES URAFTSlicerHost)

# Runs the modules found in <build>/bin (or $URAFT_MODULE_FOLDER), which are built first; a module's own tests
# skip while its executable or XML is missing from that folder.
uraft_add_gtest(URAFTSlicerHostTests
  SOURCES
    SlicerHost/uraftHostFixture.cxx
    SlicerHost/uraftModuleContractTest.cxx
    SlicerHost/uraftModuleBadInputTest.cxx
  LIBRARIES URAFTSlicerHost URAFTCommon
  LABELS host)
foreach(module SimulateRespiratoryUltrasound URAFTRegistration URAFTTrain RespiratoryMotionCompensation)
  if(TARGET ${module})
    add_dependencies(URAFTSlicerHostTests ${module})
  endif()
endforeach()

# ---- File formats of ReadImage/WriteImage and ReadSequence/WriteSequence
uraft_add_gtest(URAFTFormatTests
  SOURCES Formats/uraftFormatTest.cxx
  LIBRARIES URAFTCommon opencv_core opencv_videoio)

# ---- Benchmarks of the registration methods (accuracy, speed, memory)
add_subdirectory(Benchmark)

# ---- The installed package: find_package(URAFT) from an outside project, whose installed program registers a pair
if(TARGET SimulateRespiratoryUltrasound)
  add_test(NAME URAFTPackageInstallAndUse
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/Package
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package
      -DSIMULATOR=$<TARGET_FILE:SimulateRespiratoryUltrasound>
      -DGENERATOR=${CMAKE_GENERATOR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/Package/RunPackageTest.cmake)
  set_tests_properties(URAFTPackageInstallAndUse PROPERTIES LABELS "package" TIMEOUT 900)
endif()
