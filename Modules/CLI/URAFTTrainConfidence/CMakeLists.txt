# Command-line module: training of the network that gives a registration its per-pixel confidence.
uraft_add_cli_module(URAFTTrainConfidence
  LIBRARIES URAFTTrainingData URAFTTraining URAFTNetwork URAFTCommon URAFTRegistrationLib)

if(BUILD_TESTING)
  add_test(NAME URAFTTrainConfidence.TrainsAModelTheCompensationUses
    COMMAND "${CMAKE_COMMAND}" -DBIN=$<TARGET_FILE_DIR:URAFTTrainConfidence>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/confidence-training
            -P "${CMAKE_CURRENT_SOURCE_DIR}/test/RunConfidenceTraining.cmake")
  set_tests_properties(URAFTTrainConfidence.TrainsAModelTheCompensationUses PROPERTIES LABELS unit)
endif()
