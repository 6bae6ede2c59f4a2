# The charts of the reports (compensation report, training plot, benchmark), drawn with OpenCV.
add_library(URAFTPlotting STATIC src/uraftChart.cxx)
target_include_directories(URAFTPlotting PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTPlotting PUBLIC opencv_core PRIVATE URAFTCommon opencv_imgproc opencv_imgcodecs)
uraft_target_warnings(URAFTPlotting)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTPlottingTests
    SOURCES test/uraftChartTest.cxx
    LIBRARIES URAFTPlotting opencv_imgproc opencv_imgcodecs)
endif()
