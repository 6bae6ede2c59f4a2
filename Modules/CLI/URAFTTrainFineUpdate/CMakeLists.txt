# Command-line module: training of a model's fine update, its learned full-resolution correction.
uraft_add_cli_module(URAFTTrainFineUpdate
  LIBRARIES URAFTTrainingData URAFTTraining URAFTNetwork URAFTCommon)

if(BUILD_TESTING)
  add_test(NAME URAFTTrainFineUpdate.TrainsAModelTheRegistrationUses
    COMMAND "${CMAKE_COMMAND}" -DBIN=$<TARGET_FILE_DIR:URAFTTrainFineUpdate>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fine-update-training
            -P "${CMAKE_CURRENT_SOURCE_DIR}/test/RunFineUpdateTraining.cmake")
  set_tests_properties(URAFTTrainFineUpdate.TrainsAModelTheRegistrationUses PROPERTIES LABELS unit)
endif()
