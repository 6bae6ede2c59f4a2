# Image types, single-image and sequence I/O and atomic outputs, shared by all libraries and modules.
add_library(URAFTCommon STATIC
  src/uraftAtomicOutput.cxx
  src/uraftFrameWarp.cxx
  src/uraftImageTypes.cxx
  src/uraftSequenceIO.cxx
  src/uraftImageIO.cxx)
target_include_directories(URAFTCommon PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTCommon
  PUBLIC ${ITK_LIBRARIES}
  PRIVATE opencv_core opencv_imgproc opencv_videoio)
uraft_target_warnings(URAFTCommon)

if(BUILD_TESTING)
  # Unit tests of the library; append further test sources to this list.
  set(URAFTCommonTests_SOURCES
    test/uraftSequenceIOTest.cxx test/uraftImageIOTest.cxx test/uraftAtomicOutputTest.cxx)
  uraft_add_gtest(URAFTCommonTests
    SOURCES ${URAFTCommonTests_SOURCES}
    LIBRARIES URAFTCommon opencv_core opencv_videoio)

  # Tests reading the PLUS sample recordings in URAFT_SHARED_DATA_DIR (skipped when the folder is absent).
  uraft_add_gtest(URAFTCommonSharedDataTests
    SOURCES test/uraftSequenceIOSharedDataTest.cxx
    LIBRARIES URAFTCommon
    LABELS SharedData)
endif()
