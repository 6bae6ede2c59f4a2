// Gives a U-RAFT model its fine update: pairs with a known answer, registered by the network, teach it what the
// network's field misses at the images' own resolution.

#include "URAFTTrainFineUpdateXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftFineUpdateTraining.h"
#include "uraftFlowEstimator.h"
#include "uraftProgressReporter.h"
#include "uraftSequenceIO.h"
#include "uraftTrainingData.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace
{

using namespace uraft;

/** `count` labelled pairs registered by `estimator`: a simulated breathing sequence's pairs for `simulatedShare` of
 *  them (each sequence drawn from the next seed), recorded known-motion pairs for the rest. */
FineUpdatePool
RegisterPairs(FlowEstimator & estimator, int count, double simulatedShare, const BreathingPairOptions & breathingOptions,
              const SampleSource & recorded, std::uint64_t & nextSeed, std::mt19937_64 & random,
              const std::string & label)
{
  cli::ProgressBar bar(label, count, std::cerr);
  std::vector<FineUpdatePool> pools;
  const int simulated = static_cast<int>(std::lround(simulatedShare * count));
  std::vector<TrainingSample> breathing;
  size_t next = 0; // the next unregistered pair of `breathing`
  for (int i = 0; i < count; ++i)
  {
    if (i < simulated)
    {
      if (next == breathing.size())
      {
        breathing = SimulateBreathingPairs(breathingOptions, nextSeed++);
        next = 0;
      }
      pools.push_back(RegisterForFineUpdate(estimator, breathing[next++]));
    }
    else
    {
      pools.push_back(RegisterForFineUpdate(estimator, recorded(random)));
    }
    bar.Update(i + 1);
  }
  bar.Finish();
  return count > 0 ? ConcatenateFineUpdatePools(pools) : FineUpdatePool{};
}

int
DoIt(cli::Arguments & a)
{
  if (a.GetInt("pairSize") % 8 != 0)
  {
    throw cli::UsageError("--pairSize must be a multiple of 8");
  }
  if (a.GetInt("cropSize") > a.GetInt("pairSize"))
  {
    throw cli::UsageError("--cropSize cannot exceed --pairSize");
  }
  if (!a.HasValue("outputModel"))
  {
    throw cli::UsageError("give --outputModel");
  }
  SetNumberOfThreads(a.GetInt("threads"));
  Model model = LoadModel(a.HasValue("model") ? std::filesystem::path(a.GetString("model")) : DefaultModelPath());
  std::vector<ImageSequence> sequences;
  if (a.HasValue("trainingSequences"))
  {
    for (const auto & path : a.GetStringVector("trainingSequences"))
    {
      sequences.push_back(ReadSequence(path, 0.0, 2));
    }
  }

  std::mt19937_64 random(static_cast<std::uint64_t>(a.GetInt("seed")));
  torch::manual_seed(a.GetInt("seed"));
  // The pairs are registered as the network alone registers before a fine update: its calibration, no residual pass,
  // and not the model's own fine update, where it has one (the shipped model does).
  FlowEstimator estimator(model);
  estimator.SetNetworkScale(a.GetDouble("networkScale"));
  estimator.SetFineUpdateIterations(0);
  const double simulatedShare = sequences.empty() ? 1.0 : a.GetDouble("simulatedFraction");
  BreathingPairOptions breathing;
  breathing.size = a.GetInt("pairSize");
  SampleSource recorded;
  if (!sequences.empty())
  {
    KnownMotionPairOptions known;
    known.size = breathing.size;
    known.motion.maximumDisplacement = a.GetDouble("maximumDisplacement");
    known.motion.correlationLength = a.GetDouble("correlationLength");
    recorded = MakeKnownMotionPairSource(sequences, known);
  }
  std::uint64_t seed = FirstTrainingSeed + static_cast<std::uint64_t>(a.GetInt("seed")) * 100000;
  const FineUpdatePool training =
    RegisterPairs(estimator, a.GetInt("pairs"), simulatedShare, breathing, recorded, seed, random, "registering");
  const FineUpdatePool validation =
    RegisterPairs(estimator, a.GetInt("validationPairs"), simulatedShare, breathing, recorded, seed, random, "validation");

  FineUpdateTrainingOptions options;
  options.steps = a.GetInt("steps");
  options.batchSize = a.GetInt("batchSize");
  options.cropSize = a.GetInt("cropSize");
  options.iterations = a.GetInt("fineIterations");
  options.learningRate = a.GetDouble("learningRate");
  options.seed = static_cast<std::uint64_t>(a.GetInt("seed"));
  model.fineUpdate = FineUpdateBlock();
  cli::ProgressBar bar("training", options.steps, std::cerr);
  const auto last = TrainFineUpdate(model.fineUpdate, training, validation, options,
                                    [&bar](const FineUpdateTrainingProgress & progress) {
                                      std::ostringstream status;
                                      status << "loss " << progress.loss;
                                      bar.Update(progress.step, status.str());
                                    });
  bar.Finish();

  std::ostringstream description;
  description << model.metadata.trainingData << "; fine update: " << a.GetInt("pairs") << " pairs of "
              << breathing.size << " px (simulated breathing share " << simulatedShare
              << ", recorded frames warped by known fields up to " << a.GetDouble("maximumDisplacement")
              << " px, correlated over " << a.GetDouble("correlationLength") << " px)";
  for (const auto & path : sequences.empty() ? std::vector<std::string>{} : a.GetStringVector("trainingSequences"))
  {
    description << "; " << std::filesystem::path(path).filename().string();
  }
  description << ", network at scale " << a.GetDouble("networkScale") << ", " << options.steps << " steps on "
              << options.cropSize << "-px crops, seed " << a.GetInt("seed");
  model.metadata.trainingData = description.str();
  model.metadata.fineUpdateIterations = options.iterations;
  SaveModel(model, a.GetString("outputModel"));

  const double networkError = validation.fixed.defined() ? FineUpdateError(model.fineUpdate, validation, 0) : -1.0;
  std::cout << "Validation error " << networkError << " px for the network, " << last.validationError
            << " px with the fine update\n";
  a.SetReturnValue("networkError", networkError);
  a.SetReturnValue("validationError", last.validationError);
  return EXIT_SUCCESS;
}

} // namespace

int
main(int argc, char * argv[])
{
  return cli::RunModule(URAFTTrainFineUpdateXML, argc, argv, DoIt);
}
