// Trains the confidence network: pairs with a known answer, registered forward and backward by the U-RAFT
// pipeline, teach it the expected end-point error of a field.

#include "URAFTTrainConfidenceXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftConfidenceRegistrations.h"
#include "uraftFieldRefinement.h"
#include "uraftFlowEstimator.h"
#include "uraftProgressReporter.h"
#include "uraftRegistrationMethods.h"
#include "uraftSequenceIO.h"
#include "uraftTrainingData.h"

#include <iostream>
#include <memory>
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

/** Registers `count` pairs, pair i by methods[i % methods.size()], so that the pool holds each pipeline's errors. */
ConfidencePool
RegisterPairs(const SampleSource & pairs, const std::vector<std::unique_ptr<RegistrationMethod>> & methods, int count,
              std::mt19937_64 & random, const std::string & label)
{
  cli::ProgressBar bar(label, count, std::cerr);
  std::vector<ConfidencePool> pools;
  for (int i = 0; i < count; ++i)
  {
    pools.push_back(RegisterForConfidence(*methods[static_cast<size_t>(i) % methods.size()], pairs(random)));
    bar.Update(i + 1);
  }
  bar.Finish();
  return count > 0 ? ConcatenatePools(pools) : ConfidencePool{};
}

/** One U-RAFT pipeline per --fieldRefinements entry. */
std::vector<std::unique_ptr<RegistrationMethod>>
RegistrationPipelines(const cli::Arguments & a)
{
  std::vector<std::unique_ptr<RegistrationMethod>> methods;
  for (const auto & name : a.GetStringVector("fieldRefinements"))
  {
    RegistrationMethodSettings settings;
    settings.uraft.threads = a.GetInt("threads");
    try
    {
      settings.uraft.fieldRefinement.method = ParseFieldRefinement(name);
    }
    catch (const std::invalid_argument & error)
    {
      throw cli::UsageError(std::string("--fieldRefinements: ") + error.what());
    }
    if (a.HasValue("model"))
    {
      settings.uraft.modelFileName = a.GetString("model");
    }
    methods.push_back(CreateRegistrationMethod("uraft", settings));
  }
  if (methods.empty())
  {
    throw cli::UsageError("--fieldRefinements needs at least one of auto, dis or none");
  }
  return methods;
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
  const auto methods = RegistrationPipelines(a);

  std::mt19937_64 random(static_cast<std::uint64_t>(a.GetInt("seed")));
  torch::manual_seed(a.GetInt("seed"));
  ConfidenceModel model;
  model.network = ConfidenceNetwork();
  const SampleSource pairs = LabelledPairs(a);
  const ConfidencePool training = RegisterPairs(pairs, methods, a.GetInt("pairs"), random, "registering");
  const ConfidencePool validation = RegisterPairs(pairs, methods, a.GetInt("validationPairs"), random, "validation");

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
              << " with field refinement " << a.GetString("fieldRefinements")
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
