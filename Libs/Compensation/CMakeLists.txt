# Respiratory motion compensation of 2D+t ultrasound: registration of every frame to a reference (U-RAFT or the
# demons baselines), compensated sequence, residual motion, respiratory spectrum and rate, streamed frame by frame.
# Logic only (no GUI).
add_library(URAFTCompensation STATIC
  src/uraftFrameSource.cxx
  src/uraftFrequencyMapAccumulator.cxx
  src/uraftMotionCompensation.cxx
  src/uraftRespiratorySignalAccumulator.cxx
  src/uraftRespiratorySpectrum.cxx
  src/uraftSlidingRespiration.cxx)
target_include_directories(URAFTCompensation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTCompensation
  PUBLIC URAFTCommon URAFTRegistrationLib URAFTMetrics ${ITK_LIBRARIES} Eigen3::Eigen # the accumulators hold Eigen matrices
  PRIVATE VTK::CommonMath VTK::CommonCore)
uraft_target_warnings(URAFTCompensation)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTCompensationTests
    SOURCES
      test/uraftAnalysisAccumulatorsTest.cxx
      test/uraftRespiratorySpectrumTest.cxx
      test/uraftMotionCompensationTest.cxx
      test/uraftSlidingRespirationTest.cxx
    LIBRARIES URAFTCompensation URAFTSimulation URAFTMetrics URAFTNetwork)
endif()
