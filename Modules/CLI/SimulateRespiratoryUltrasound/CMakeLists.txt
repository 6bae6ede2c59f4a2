uraft_add_cli_module(SimulateRespiratoryUltrasound LIBRARIES URAFTSimulation URAFTCommon)

if(BUILD_TESTING)
  # Runs the built executable end to end and checks what it writes.
  uraft_add_gtest(SimulateRespiratoryUltrasoundTests
    SOURCES test/SimulateRespiratoryUltrasoundTest.cxx
    LIBRARIES URAFTCommon)
  target_compile_definitions(SimulateRespiratoryUltrasoundTests PRIVATE
    SIMULATE_RESPIRATORY_ULTRASOUND_EXECUTABLE="$<TARGET_FILE:SimulateRespiratoryUltrasound>")
  add_dependencies(SimulateRespiratoryUltrasoundTests SimulateRespiratoryUltrasound)
endif()
