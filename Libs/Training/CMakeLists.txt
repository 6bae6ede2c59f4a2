# Training of the U-RAFT network on LibTorch alone (the network-only build has it): the unsupervised losses,
# training samples and their sources, exported data sets, the trainer with its data-parallel communicator, and
# model diagnostics.
add_library(URAFTTraining STATIC
  src/uraftUnsupervisedLoss.cxx
  src/uraftCensusLoss.cxx
  src/uraftFeatureMatchingLoss.cxx
  src/uraftTrainingSample.cxx
  src/uraftSampleSources.cxx
  src/uraftTrainingDataset.cxx
  src/uraftDistributedTraining.cxx
  src/uraftTrainer.cxx
  src/uraftModelDiagnostics.cxx
  src/uraftConfidenceTraining.cxx
  src/uraftFineUpdateTraining.cxx)
target_include_directories(URAFTTraining PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTTraining PUBLIC URAFTNetwork URAFTAtomicOutput)
uraft_target_warnings(URAFTTraining)

# c10d's Gloo process group, where LibTorch ships it and libgloo-dev provides its headers.
include(CheckIncludeFileCXX)
include(CMakePushCheckState)
cmake_push_check_state(RESET)
set(CMAKE_REQUIRED_INCLUDES ${TORCH_INCLUDE_DIRS})
set(CMAKE_REQUIRED_LIBRARIES ${TORCH_LIBRARIES})
set(CMAKE_REQUIRED_DEFINITIONS -DUSE_C10D_GLOO)
set(CMAKE_REQUIRED_FLAGS -std=c++17)
set(CMAKE_REQUIRED_QUIET ON)
check_include_file_cxx(torch/csrc/distributed/c10d/ProcessGroupGloo.hpp URAFT_HAS_C10D_GLOO)
cmake_pop_check_state()
if(URAFT_HAS_C10D_GLOO)
  target_compile_definitions(URAFTTraining PRIVATE URAFT_HAS_C10D_GLOO=1 USE_C10D_GLOO)
else()
  message(STATUS "URAFT: no c10d Gloo headers (libgloo-dev): URAFTTrain will train in one process only")
  target_compile_definitions(URAFTTraining PRIVATE URAFT_HAS_C10D_GLOO=0)
endif()

if(BUILD_TESTING)
  uraft_add_gtest(URAFTTrainingCoreTests
    SOURCES
      test/uraftUnsupervisedLossTest.cxx
      test/uraftCensusLossTest.cxx
      test/uraftFeatureMatchingLossTest.cxx
      test/uraftConfidenceTrainingTest.cxx
      test/uraftFineUpdateTrainingTest.cxx
      test/uraftTrainerTest.cxx
      test/uraftTrainingDatasetTest.cxx
      test/uraftDistributedTrainingTest.cxx
    LIBRARIES URAFTTraining URAFTNetwork Threads::Threads)
endif()

if(URAFT_NETWORK_ONLY)
  return()
endif()

# Training data from the simulator and from recorded sequences, and test-time adaptation to a sequence (ITK).
add_library(URAFTTrainingData STATIC
  src/uraftTrainingData.cxx
  src/uraftSequenceAdaptation.cxx
  src/uraftConfidenceRegistrations.cxx)
target_link_libraries(URAFTTrainingData PUBLIC URAFTTraining URAFTCommon URAFTSimulation PRIVATE URAFTRegistrationLib)
uraft_target_warnings(URAFTTrainingData)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTTrainingTests
    SOURCES
      test/uraftModelDiagnosticsTest.cxx
      test/uraftTrainingDataTest.cxx
      test/uraftSequenceAdaptationTest.cxx
      test/uraftConfidenceModelQualityTest.cxx
    LIBRARIES URAFTTrainingData URAFTTraining URAFTNetwork URAFTSimulation URAFTRegistrationLib)

  # Acceptance targets of the shipped model's features and refinement; see Docs/Training.md.
  uraft_add_gtest(URAFTTrainingModelQualityTests
    SOURCES test/uraftShippedModelDiagnosticsQualityTest.cxx
    LIBRARIES URAFTTrainingData URAFTTraining URAFTNetwork
    LABELS ModelQuality)
endif()
