// The network-only build: no simulator, no image I/O and no OpenCV, so it trains on --dataset alone.

#include "URAFTTrainingPlot.h"
#include "URAFTTrainingSources.h"

namespace
{

const char * const NetworkOnly = "this network-only build trains on --dataset alone; write one with a full build's "
                                 "URAFTTrain --exportDataset";

} // namespace

TrainingInputs
RecordedAndSimulatedInputs(const uraft::cli::Arguments &, const std::function<void()> &)
{
  throw uraft::cli::UsageError(NetworkOnly);
}

uraft::TrainingDataset
ExportableDataset(const uraft::cli::Arguments &)
{
  throw uraft::cli::UsageError(NetworkOnly);
}

bool
CanPlotTraining()
{
  return false;
}

void
PlotTrainingLog(const std::filesystem::path &, const std::filesystem::path &)
{
  throw uraft::cli::UsageError("this network-only build draws no --trainingPlot (it needs OpenCV)");
}
