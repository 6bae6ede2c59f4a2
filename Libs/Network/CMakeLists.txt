# The U-RAFT network and its inference, on LibTorch only (no ITK or VTK types): encoder, correlation, update
# block, spatial transformer, model files. Training is in Libs/Training.
add_library(URAFTNetwork STATIC
  src/uraftRAFTConfiguration.cxx
  src/uraftFeatureEncoder.cxx
  src/uraftCorrelationPyramid.cxx
  src/uraftOnDemandCorrelation.cxx
  src/uraftConvGRU.cxx
  src/uraftUpdateBlock.cxx
  src/uraftRAFT.cxx
  src/uraftFineUpdateBlock.cxx
  src/uraftImagePreprocessing.cxx
  src/uraftSpatialTransformer.cxx
  src/uraftModelFile.cxx
  src/uraftInferencePrecision.cxx
  src/uraftFlowEstimator.cxx
  src/uraftNetworkGrid.cxx
  src/uraftConfidenceNetwork.cxx)
target_include_directories(URAFTNetwork PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(URAFTNetwork SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(URAFTNetwork PUBLIC ${TORCH_LIBRARIES} PRIVATE URAFTAtomicOutput)
uraft_target_warnings(URAFTNetwork)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTNetworkTests
    SOURCES
      test/uraftRAFTTest.cxx
      test/uraftSpatialTransformerTest.cxx
      test/uraftModelFileTest.cxx
      test/uraftFlowEstimatorTest.cxx
      test/uraftImagePreprocessingTest.cxx
      test/uraftNetworkGridTest.cxx
      test/uraftOnDemandCorrelationTest.cxx
      test/uraftConfidenceNetworkTest.cxx
      test/uraftFineUpdateBlockTest.cxx
    LIBRARIES URAFTNetwork)
endif()
