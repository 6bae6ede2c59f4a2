// The full build's training data: recorded sequences and the simulator.

#include "URAFTTrainingPlot.h"
#include "URAFTTrainingSources.h"

#include "uraftProgressReporter.h"
#include "uraftSequenceIO.h"
#include "uraftTensorImageBridge.h"
#include "uraftTrainingData.h"

#include <iostream>
#include <sstream>

namespace
{

using namespace uraft;

std::vector<std::string>
SequencePaths(const cli::Arguments & a)
{
  return a.HasValue("trainingSequences") ? a.GetStringVector("trainingSequences") : std::vector<std::string>{};
}

/** The share of simulated pairs: all of them without recordings. */
double
SimulatedShare(const cli::Arguments & a)
{
  return SequencePaths(a).empty() ? 1.0 : a.GetDouble("simulatedFraction");
}

SimulatedPairOptions
SimulatedPairs(const cli::Arguments & a)
{
  SimulatedPairOptions simulated;
  simulated.size = a.GetInt("cropSize");
  simulated.batchSize = a.GetInt("batchSize");
  return simulated;
}

std::string
Describe(const cli::Arguments & a)
{
  std::ostringstream text;
  text << "simulated pairs (share " << SimulatedShare(a) << ", lung+liver, random smooth deformations)";
  for (const auto & sequence : SequencePaths(a))
  {
    text << "; " << std::filesystem::path(sequence).filename().string();
  }
  return text.str();
}

std::vector<ImageSequence>
ReadSequences(const cli::Arguments & a)
{
  std::vector<ImageSequence> sequences;
  for (const auto & path : SequencePaths(a))
  {
    sequences.push_back(ReadSequence(path, 0.0, 2));
  }
  return sequences;
}

/** A recording's frames as one (T, H, W) tensor, uint8 where every intensity is one (as B-mode recordings are). */
torch::Tensor
FrameStack(const ImageSequence & sequence)
{
  std::vector<torch::Tensor> frames;
  for (const auto & frame : sequence.frames)
  {
    frames.push_back(ImageToTensor(frame));
  }
  auto stack = torch::stack(frames);
  const bool bytes = stack.min().item<double>() >= 0.0 && stack.max().item<double>() <= 255.0 &&
                     torch::equal(stack, stack.round());
  return bytes ? stack.to(torch::kUInt8) : stack;
}

} // namespace

TrainingInputs
RecordedAndSimulatedInputs(const cli::Arguments & a, const std::function<void()> & beforeValidation)
{
  const auto sequences = ReadSequences(a);
  const double simulatedShare = SimulatedShare(a);
  std::vector<std::pair<SampleSource, double>> sources;
  if (simulatedShare > 0.0)
  {
    sources.emplace_back(MakeSimulatedPairSource(SimulatedPairs(a)), simulatedShare);
  }
  if (!sequences.empty() && simulatedShare < 1.0)
  {
    sources.emplace_back(MakeSequencePairSource(sequences, RecordedPairs(a)), 1.0 - simulatedShare);
  }
  TrainingInputs inputs;
  inputs.pairs = MixSources(std::move(sources));
  beforeValidation();
  inputs.validation = MakeSimulatedValidationSet(SimulatedPairs(a), a.GetInt("validationPairs"));
  inputs.description = Describe(a);
  return inputs;
}

TrainingDataset
ExportableDataset(const cli::Arguments & a)
{
  TrainingDataset dataset;
  for (const auto & sequence : ReadSequences(a))
  {
    if (sequence.frames.size() >= 2)
    {
      dataset.sequences.push_back(FrameStack(sequence));
    }
  }
  dataset.simulatedFraction = SimulatedShare(a);
  dataset.description = Describe(a);
  // The seeds the simulated source would draw for this --seed.
  const int count = dataset.simulatedFraction > 0.0 ? a.GetInt("exportSimulatedPairs") : 0;
  std::mt19937_64 random(static_cast<std::uint64_t>(a.GetInt("seed")));
  const SimulatedPairOptions options = SimulatedPairs(a);
  cli::ProgressBar bar("simulating", count, std::cerr);
  std::vector<TrainingSample> simulated;
  for (int i = 0; i < count; ++i)
  {
    simulated.push_back(SimulatePair(options, FirstTrainingSeed | (random() >> 24)));
    bar.Update(i + 1, "");
  }
  bar.Finish();
  if (!simulated.empty())
  {
    dataset.simulated = ConcatenateSamples(simulated);
  }
  dataset.validation = MakeSimulatedValidationSet(options, a.GetInt("validationPairs"));
  return dataset;
}

bool
CanPlotTraining()
{
  return true;
}
