# Command-line module: live respiratory motion compensation of frames streamed over OpenIGTLink.
uraft_add_cli_module(LiveRespiratoryMotionCompensation
  LIBRARIES URAFTLive URAFTCompensation URAFTModuleSettings URAFTCommon)

if(BUILD_TESTING)
  # Replays simulated sequences with URAFTReplayServer and checks what the module serves and records; alone, since
  # a busy core drops frames.
  uraft_add_gtest(LiveRespiratoryMotionCompensationCLITests SERIAL
    SOURCES test/LiveRespiratoryMotionCompensationCLITest.cxx
    LIBRARIES URAFTLive URAFTCommon URAFTSimulation)
  target_compile_definitions(LiveRespiratoryMotionCompensationCLITests PRIVATE
    LIVE_EXECUTABLE="$<TARGET_FILE:LiveRespiratoryMotionCompensation>"
    REPLAY_EXECUTABLE="$<TARGET_FILE:URAFTReplayServer>"
    OFFLINE_EXECUTABLE="$<TARGET_FILE:RespiratoryMotionCompensation>")
  add_dependencies(LiveRespiratoryMotionCompensationCLITests LiveRespiratoryMotionCompensation URAFTReplayServer
    RespiratoryMotionCompensation)
endif()
