// Gives a U-RAFT model its fine update: pairs with a known answer, registered by the network, teach it what the
// network's field misses at the images' own resolution.

#include "URAFTTrainFineUpdateXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftFineUpdateTraining.h"
#include "uraftFlowEstimator.h"
#include "uraftProgressReporter.h"
#include "uraftSequenceIO.h"
#include "uraftTrainingData.h"

#include <iostream>
#include <sstream>

namespace
{

using namespace uraft;

FineUpdatePool
RegisterPairs(const SampleSource & pairs, FlowEstimator & estimator, int count, std::mt19937_64 & random,
              const std::string & label)
{
  cli::ProgressBar bar(label, count, std::cerr);
  std::vector<FineUpdatePool> pools;
  for (int i = 0; i < count; ++i)
  {
    pools.push_back(RegisterForFineUpdate(estimator, pairs(random)));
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
  // The pairs are registered as the network alone registers: full resolution, its calibration, no residual pass.
  FlowEstimator estimator(model);
  LabelledPairOptions labelled;
  labelled.size = a.GetInt("pairSize");
  labelled.simulatedShare = a.GetDouble("simulatedFraction");
  labelled.maximumSimulatedDisplacement = a.GetDouble("maximumSimulatedDisplacement");
  labelled.warped.maximumAmplitude = a.GetDouble("maximumWarp");
  const SampleSource pairs = MakeLabelledPairSource(sequences, labelled);
  const FineUpdatePool training = RegisterPairs(pairs, estimator, a.GetInt("pairs"), random, "registering");
  const FineUpdatePool validation = RegisterPairs(pairs, estimator, a.GetInt("validationPairs"), random, "validation");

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
              << a.GetInt("pairSize") << " px (simulated share "
              << (sequences.empty() ? 1.0 : a.GetDouble("simulatedFraction")) << ")";
  for (const auto & path : sequences.empty() ? std::vector<std::string>{} : a.GetStringVector("trainingSequences"))
  {
    description << "; " << std::filesystem::path(path).filename().string();
  }
  description << ", " << options.steps << " steps on " << options.cropSize << "-px crops, seed " << a.GetInt("seed");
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
