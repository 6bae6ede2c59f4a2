# Command-line module: unsupervised training of the U-RAFT network. The network-only build trains on exported
# data sets alone; the full one also reads recordings, runs the simulator and plots.
if(URAFT_NETWORK_ONLY)
  uraft_add_cli_module(URAFTTrain
    SOURCES URAFTTrainingSourcesNetworkOnly.cxx
    LIBRARIES URAFTTraining URAFTNetwork)
  return()
endif()
uraft_add_cli_module(URAFTTrain
  SOURCES URAFTTrainingSources.cxx URAFTTrainingPlot.cxx
  LIBRARIES URAFTTrainingData URAFTTraining URAFTNetwork URAFTCommon URAFTRegistrationLib URAFTPlotting)

if(BUILD_TESTING)
  # The network-only tree, built against this build's LibTorch, and the round trip through it.
  set(network_only_build "${PROJECT_BINARY_DIR}/network-only")
  add_test(NAME URAFTTrain.NetworkOnlyBuild
    COMMAND "${CMAKE_COMMAND}" -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${network_only_build} -DTORCH_DIR=${Torch_DIR}
            -P "${CMAKE_CURRENT_SOURCE_DIR}/test/BuildNetworkOnly.cmake")
  set_tests_properties(URAFTTrain.NetworkOnlyBuild PROPERTIES FIXTURES_SETUP NetworkOnlyBuild LABELS NetworkOnly)
  add_test(NAME URAFTTrain.NetworkOnlyRoundTrip
    COMMAND "${CMAKE_COMMAND}" -DBIN=$<TARGET_FILE_DIR:URAFTTrain> -DNETWORK_ONLY_BIN=${network_only_build}/bin
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/network-only-round-trip
            -P "${CMAKE_CURRENT_SOURCE_DIR}/test/RunNetworkOnlyRoundTrip.cmake")
  set_tests_properties(URAFTTrain.NetworkOnlyRoundTrip PROPERTIES FIXTURES_REQUIRED NetworkOnlyBuild LABELS NetworkOnly)

  add_test(NAME URAFTTrain.DataParallelTraining
    COMMAND "${CMAKE_COMMAND}" -DBIN=$<TARGET_FILE_DIR:URAFTTrain> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/data-parallel
            -P "${CMAKE_CURRENT_SOURCE_DIR}/test/RunDataParallelTraining.cmake")
  set_tests_properties(URAFTTrain.DataParallelTraining PROPERTIES LABELS unit)
  if(NOT URAFT_HAS_C10D_GLOO)
    set_tests_properties(URAFTTrain.DataParallelTraining PROPERTIES DISABLED TRUE)
  endif()
endif()
