# Registration quality measures: end-point error, displacement statistics, folding, NCC, MS-SSIM.
add_library(URAFTMetrics STATIC
  src/uraftMetricRegion.cxx
  src/uraftConfidenceCalibration.cxx
  src/uraftRegistrationMetrics.cxx
  src/uraftImageSimilarity.cxx)
target_include_directories(URAFTMetrics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTMetrics PUBLIC URAFTCommon ${ITK_LIBRARIES})
uraft_target_warnings(URAFTMetrics)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTMetricsTests
    SOURCES test/uraftConfidenceCalibrationTest.cxx test/uraftRegistrationMetricsTest.cxx test/uraftImageSimilarityTest.cxx
    LIBRARIES URAFTMetrics)
endif()
