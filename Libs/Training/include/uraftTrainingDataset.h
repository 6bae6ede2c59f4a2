#ifndef uraftTrainingDataset_h
#define uraftTrainingDataset_h

#include "uraftSampleSources.h"
#include "uraftTrainingSample.h"

#include <filesystem>
#include <string>
#include <vector>

namespace uraft
{

/** Training pairs as plain tensors, written by the full build's URAFTTrain --exportDataset and read by any build,
 *  the network-only one included: a trainer on a machine with LibTorch alone trains on what the simulator and the
 *  recordings gave elsewhere. */
struct TrainingDataset
{
  std::vector<torch::Tensor> sequences; ///< one (T, H, W) tensor of raw intensities per recording
  TrainingSample simulated;             ///< (N, 1, S, S) labelled simulated pairs, S the crop size; may be empty
  std::vector<TrainingSample> validation; ///< labelled pairs never trained on
  double simulatedFraction = 1.0;       ///< share of batches drawn from the simulated pairs
  std::string description;              ///< what the pairs are, for the trained model's metadata
};

/** Writes the data set to one file (float16 intensities and flows, uint8 recordings kept as they are), under a
 *  temporary name renamed at the end; throws std::runtime_error naming the file. */
void WriteTrainingDataset(const TrainingDataset & dataset, const std::filesystem::path & path);

/** Reads a file of WriteTrainingDataset; a missing, truncated or foreign file throws std::runtime_error with a
 *  one-line message naming it. Tensors come back as float32, recordings in their stored type. */
TrainingDataset ReadTrainingDataset(const std::filesystem::path & path);

/** The batches of a data set, in its shares: its simulated pairs (whose crop size must equal `recorded.size`) and
 *  pairs of frames of its recordings. Throws std::invalid_argument when it has neither, or the sizes differ. */
SampleSource MakeDatasetSource(const TrainingDataset & dataset, const SequencePairOptions & recorded);

} // namespace uraft

#endif
