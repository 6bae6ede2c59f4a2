# Command-line module: unsupervised training of the U-RAFT network.
uraft_add_cli_module(URAFTTrain
  SOURCES URAFTTrainingPlot.cxx
  LIBRARIES URAFTTraining URAFTNetwork URAFTCommon URAFTPlotting)
