# Command-line module: deformable registration of two 2-D frames (U-RAFT network or ITK demons baselines).
uraft_add_cli_module(URAFTRegistration LIBRARIES URAFTModuleSettings URAFTRegistrationLib URAFTCommon URAFTMetrics)

if(BUILD_TESTING)
  # Runs the executable on files and checks the physical-space round trip of its outputs.
  uraft_add_gtest(URAFTRegistrationCLITests
    SOURCES test/URAFTRegistrationCLITest.cxx
    LIBRARIES URAFTCommon URAFTMetrics URAFTNetwork)
  target_include_directories(URAFTRegistrationCLITests PRIVATE "${PROJECT_SOURCE_DIR}/Libs/Registration/test")
  target_compile_definitions(URAFTRegistrationCLITests PRIVATE
    URAFT_REGISTRATION_EXECUTABLE="$<TARGET_FILE:URAFTRegistration>")
  add_dependencies(URAFTRegistrationCLITests URAFTRegistration)
endif()
