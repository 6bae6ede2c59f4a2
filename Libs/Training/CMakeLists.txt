# Training of the U-RAFT network: the unsupervised losses, training samples, the trainer and model diagnostics
# (LibTorch only), and the training data: simulated labelled pairs and unlabelled pairs from recorded sequences.
add_library(URAFTTraining STATIC
  src/uraftUnsupervisedLoss.cxx
  src/uraftFeatureMatchingLoss.cxx
  src/uraftTrainingSample.cxx
  src/uraftTrainer.cxx
  src/uraftModelDiagnostics.cxx
  src/uraftTrainingData.cxx
  src/uraftSequenceAdaptation.cxx)
target_include_directories(URAFTTraining PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTTraining PUBLIC URAFTNetwork URAFTCommon PRIVATE URAFTSimulation URAFTRegistrationLib)
uraft_target_warnings(URAFTTraining)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTTrainingTests
    SOURCES
      test/uraftUnsupervisedLossTest.cxx
      test/uraftFeatureMatchingLossTest.cxx
      test/uraftTrainerTest.cxx
      test/uraftModelDiagnosticsTest.cxx
      test/uraftTrainingDataTest.cxx
      test/uraftSequenceAdaptationTest.cxx
    LIBRARIES URAFTTraining URAFTNetwork URAFTSimulation)

  # Acceptance targets of the shipped model's features and refinement; see Docs/Training.md.
  uraft_add_gtest(URAFTTrainingModelQualityTests
    SOURCES test/uraftShippedModelDiagnosticsQualityTest.cxx
    LIBRARIES URAFTTraining URAFTNetwork
    LABELS ModelQuality)
endif()
