# Atomic outputs (standard library only): every module's way of writing files, the network-only build's too.
add_library(URAFTAtomicOutput STATIC src/uraftAtomicOutput.cxx)
target_include_directories(URAFTAtomicOutput PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
uraft_target_warnings(URAFTAtomicOutput)
if(URAFT_NETWORK_ONLY)
  return()
endif()

# Image types, single-image and sequence I/O, shared by all libraries and modules.
find_package(ZLIB REQUIRED) # inflates compressed MetaImage sequences for reading frame by frame
add_library(URAFTCommon STATIC
  src/uraftFrameWarp.cxx
  src/uraftFrameRate.cxx
  src/uraftImageTypes.cxx
  src/uraftSequenceIO.cxx
  src/uraftSequenceFrameReader.cxx
  src/uraftSequenceFrameWriter.cxx
  src/uraftMetaImageSlices.cxx
  src/uraftImageIO.cxx)
target_include_directories(URAFTCommon PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTCommon
  PUBLIC URAFTAtomicOutput ${ITK_LIBRARIES}
  PRIVATE opencv_core opencv_imgproc opencv_videoio ZLIB::ZLIB)
uraft_target_warnings(URAFTCommon)

if(BUILD_TESTING)
  # Unit tests of the library; append further test sources to this list.
  set(URAFTCommonTests_SOURCES
    test/uraftSequenceIOTest.cxx test/uraftSequenceFrameStreamingTest.cxx test/uraftImageIOTest.cxx
    test/uraftAtomicOutputTest.cxx test/uraftFrameRateTest.cxx)
  uraft_add_gtest(URAFTCommonTests
    SOURCES ${URAFTCommonTests_SOURCES}
    LIBRARIES URAFTCommon opencv_core opencv_videoio)

  # Tests reading the PLUS sample recordings in URAFT_SHARED_DATA_DIR (skipped when the folder is absent).
  uraft_add_gtest(URAFTCommonSharedDataTests
    SOURCES test/uraftSequenceIOSharedDataTest.cxx
    LIBRARIES URAFTCommon
    LABELS SharedData)
endif()
