#ifndef URAFTTrainingSources_h
#define URAFTTrainingSources_h

#include "uraftCommandLine.h"
#include "uraftTrainingDataset.h"

#include <string>
#include <vector>

/** What a run trains and validates on, and how to say so in the model's metadata. */
struct TrainingInputs
{
  uraft::SampleSource pairs;
  std::vector<uraft::TrainingSample> validation;
  std::string description;
};

/** How pairs of recorded frames are drawn: --cropSize, --batchSize, --maximumFrameGap (URAFTTrain.cxx; both builds
 *  draw them, from the recordings or from a data set's). */
uraft::SequencePairOptions RecordedPairs(const uraft::cli::Arguments & a);

/** The arguments' recordings and simulated pairs (URAFTTrainingSources.cxx); the network-only build has neither
 *  and refuses with a usage error (URAFTTrainingSourcesNetworkOnly.cxx). `beforeValidation` runs between drawing
 *  the pairs and the validation set, where the model is initialised, so that a seed gives the run it always gave. */
TrainingInputs RecordedAndSimulatedInputs(const uraft::cli::Arguments & a, const std::function<void()> & beforeValidation);

/** The training data set of the arguments' recordings and simulator, as --exportDataset writes it. */
uraft::TrainingDataset ExportableDataset(const uraft::cli::Arguments & a);

/** Whether this build draws --trainingPlot (it needs OpenCV). */
bool CanPlotTraining();

#endif
