// Trains the confidence network: pairs with a known answer, registered forward and backward by the U-RAFT
// pipeline, teach it the expected end-point error of a field.

#include "URAFTTrainConfidenceXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftConfidenceRegistrations.h"
#include "uraftFlowEstimator.h"
#include "uraftProgressReporter.h"
#include "uraftRegistrationMethods.h"
#include "uraftSequenceIO.h"
#include "uraftTrainingData.h"

#include <iostream>
#include <sstream>

namespace
{

using namespace uraft;

/** Labelled pairs from the simulator and from the arguments' recordings warped by known flows. */
SampleSource
LabelledPairs(const cli::Arguments & a)
{
  std::vector<ImageSequence> sequences;
  if (a.HasValue("trainingSequences"))
  {
    for (const auto & path : a.GetStringVector("trainingSequences"))
    {
      sequences.push_back(ReadSequence(path, 0.0, 2));
    }
  }
  LabelledPairOptions options;
  options.size = a.GetInt("cropSize");
  options.simulatedShare = a.GetDouble("simulatedFraction");
  return MakeLabelledPairSource(sequences, options);
}

ConfidencePool
RegisterPairs(const SampleSource & pairs, RegistrationMethod & method, int count, std::mt19937_64 & random,
              const std::string & label)
{
  cli::ProgressBar bar(label, count, std::cerr);
  std::vector<ConfidencePool> pools;
  for (int i = 0; i < count; ++i)
  {
    pools.push_back(RegisterForConfidence(method, pairs(random)));
    bar.Update(i + 1);
  }
  bar.Finish();
  return count > 0 ? ConcatenatePools(pools) : ConfidencePool{};
}

int
DoIt(cli::Arguments & a)
{
  if (a.GetInt("cropSize") % 8 != 0)
  {
    throw cli::UsageError("--cropSize must be a multiple of 8");
  }
  if (!a.HasValue("outputModel"))
  {
    throw cli::UsageError("give --outputModel");
  }
  SetNumberOfThreads(a.GetInt("threads"));
  RegistrationMethodSettings settings;
  settings.uraft.threads = a.GetInt("threads");
  // The shipped confidence learned DIS-refined fields, which the live module and the dis method also give it; trained
  // on the fine update's, it ranked those far worse (Docs/Notebook.md, 2026-12-24).
  settings.uraft.fieldRefinement.method = FieldRefinement::DenseInverseSearch;
  if (a.HasValue("model"))
  {
    settings.uraft.modelFileName = a.GetString("model");
  }
  const auto method = CreateRegistrationMethod("uraft", settings);

  std::mt19937_64 random(static_cast<std::uint64_t>(a.GetInt("seed")));
  torch::manual_seed(a.GetInt("seed"));
  ConfidenceModel model;
  model.network = ConfidenceNetwork();
  const SampleSource pairs = LabelledPairs(a);
  const ConfidencePool training = RegisterPairs(pairs, *method, a.GetInt("pairs"), random, "registering");
  const ConfidencePool validation = RegisterPairs(pairs, *method, a.GetInt("validationPairs"), random, "validation");

  ConfidenceTrainingOptions options;
  options.steps = a.GetInt("steps");
  options.batchSize = a.GetInt("batchSize");
  options.learningRate = a.GetDouble("learningRate");
  options.seed = static_cast<std::uint64_t>(a.GetInt("seed"));
  cli::ProgressBar bar("training", options.steps, std::cerr);
  const auto last = TrainConfidenceNetwork(model.network, training, validation, options,
                                           [&bar](const ConfidenceTrainingProgress & progress) {
                                             std::ostringstream status;
                                             status << "loss " << progress.loss;
                                             bar.Update(progress.step, status.str());
                                           });
  bar.Finish();

  std::ostringstream description;
  description << a.GetInt("pairs") << " pairs of " << a.GetInt("cropSize") << " px (simulated share "
              << (a.HasValue("trainingSequences") ? a.GetDouble("simulatedFraction") : 1.0) << ")";
  if (a.HasValue("trainingSequences"))
  {
    for (const auto & path : a.GetStringVector("trainingSequences"))
    {
      description << "; " << std::filesystem::path(path).filename().string();
    }
  }
  description << "; registered by the U-RAFT pipeline"
              << (a.HasValue("model") ? " of " + std::filesystem::path(a.GetString("model")).filename().string() : "")
              << "; seed " << a.GetInt("seed");
  model.trainingData = description.str();
  model.trainingSteps = options.steps;
  SaveConfidenceModel(model, a.GetString("outputModel"));

  const double meanError = (training.error * training.mask).sum().item<double>() / training.mask.sum().item<double>();
  std::cout << "Validation loss " << last.validationLoss << ", mean error of the training registrations " << meanError
            << " px\n";
  a.SetReturnValue("validationLoss", last.validationLoss);
  a.SetReturnValue("meanError", meanError);
  return EXIT_SUCCESS;
}

} // namespace

int
main(int argc, char * argv[])
{
  return cli::RunModule(URAFTTrainConfidenceXML, argc, argv, DoIt);
}
