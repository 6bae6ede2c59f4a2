# Command-line module: respiratory motion compensation of a 2D+t ultrasound sequence (U-RAFT or demons), with
# tables, spectrum and a PNG report drawn with OpenCV.
uraft_add_cli_module(RespiratoryMotionCompensation
  SOURCES RespiratoryMotionCompensationReport.cxx
  LIBRARIES URAFTCompensation URAFTTrainingData URAFTModuleSettings URAFTCommon URAFTPlotting opencv_core opencv_imgproc)

if(BUILD_TESTING)
  # Runs the executable on simulated sequences and checks every output.
  uraft_add_gtest(RespiratoryMotionCompensationCLITests
    SOURCES test/RespiratoryMotionCompensationCLITest.cxx
    LIBRARIES URAFTCommon URAFTSimulation URAFTMetrics URAFTNetwork opencv_core opencv_imgcodecs)
  target_compile_definitions(RespiratoryMotionCompensationCLITests PRIVATE
    RESPIRATORY_MOTION_COMPENSATION_EXECUTABLE="$<TARGET_FILE:RespiratoryMotionCompensation>")
  add_dependencies(RespiratoryMotionCompensationCLITests RespiratoryMotionCompensation)
endif()
