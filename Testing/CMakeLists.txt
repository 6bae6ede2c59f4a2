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

# Runs the modules found in <build>/bin (or $URAFT_MODULE_FOLDER); the established ones are built first. A module
# without a dependency here (RespiratoryMotionCompensation) is included as soon as its executable and XML are in
# the folder, and its own tests skip until then.
uraft_add_gtest(URAFTSlicerHostTests
  SOURCES
    SlicerHost/uraftHostFixture.cxx
    SlicerHost/uraftModuleContractTest.cxx
    SlicerHost/uraftModuleBadInputTest.cxx
  LIBRARIES URAFTSlicerHost URAFTCommon
  LABELS host)
foreach(module SimulateRespiratoryUltrasound URAFTRegistration URAFTTrain)
  if(TARGET ${module})
    add_dependencies(URAFTSlicerHostTests ${module})
  endif()
endforeach()

# ---- File formats of ReadImage/WriteImage and ReadSequence/WriteSequence
uraft_add_gtest(URAFTFormatTests
  SOURCES Formats/uraftFormatTest.cxx
  LIBRARIES URAFTCommon opencv_core opencv_videoio)
