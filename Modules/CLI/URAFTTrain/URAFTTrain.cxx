// Unsupervised training of a U-RAFT network on recorded and simulated ultrasound.

#include "URAFTTrainXMLDescription.h"
#include "URAFTTrainingPlot.h"

#include "uraftCommandLine.h"
#include "uraftFlowEstimator.h"
#include "uraftProgressReporter.h"
#include "uraftSequenceIO.h"
#include "uraftTrainer.h"
#include "uraftTrainingData.h"

#include <chrono>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace
{

using namespace uraft;

std::string
CurrentTime()
{
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::ostringstream text;
  text << std::put_time(std::gmtime(&now), "%Y-%m-%dT%H:%M:%SZ");
  return text.str();
}

std::string
Describe(const cli::Arguments & a, const std::vector<std::string> & sequences, double simulatedShare)
{
  std::ostringstream text;
  text << "simulated pairs (share " << simulatedShare << ", lung+liver, random smooth deformations)";
  for (const auto & sequence : sequences)
  {
    text << "; " << std::filesystem::path(sequence).filename().string();
  }
  text << "; steps " << a.GetInt("steps") << ", batch " << a.GetInt("batchSize") << ", crop " << a.GetInt("cropSize")
       << ", seed " << a.GetInt("seed");
  return text.str();
}

/** Refuses argument combinations the description cannot express. */
void CheckArguments(const cli::Arguments & a)
{
  if (a.GetInt("cropSize") % 8 != 0)
  {
    throw cli::UsageError("--cropSize must be a multiple of 8");
  }
  if (a.HasValue("trainingPlot") && !a.HasValue("log"))
  {
    throw cli::UsageError("--trainingPlot needs --log");
  }
  if (a.GetDouble("warpPairMinimumAmplitude") > a.GetDouble("warpPairAmplitude"))
  {
    throw cli::UsageError("--warpPairMinimumAmplitude must not exceed --warpPairAmplitude");
  }
  if (a.GetBool("resume") && !a.HasValue("checkpointDirectory"))
  {
    throw cli::UsageError("--resume needs --checkpointDirectory");
  }
}

std::vector<std::string> SequencePaths(const cli::Arguments & a)
{
  return a.HasValue("trainingSequences") ? a.GetStringVector("trainingSequences") : std::vector<std::string>{};
}

/** The share of simulated pairs: all of them without recordings. */
double SimulatedShare(const cli::Arguments & a)
{
  return SequencePaths(a).empty() ? 1.0 : a.GetDouble("simulatedFraction");
}

SimulatedPairOptions SimulatedPairs(const cli::Arguments & a)
{
  SimulatedPairOptions simulated;
  simulated.size = a.GetInt("cropSize");
  simulated.batchSize = a.GetInt("batchSize");
  return simulated;
}

/** Simulated pairs mixed with pairs of frames of the recordings, in the shares the arguments give. */
SampleSource TrainingPairs(const cli::Arguments & a)
{
  std::vector<ImageSequence> sequences;
  for (const auto & path : SequencePaths(a))
  {
    sequences.push_back(ReadSequence(path, 0.0, 2));
  }
  const double simulatedShare = SimulatedShare(a);
  std::vector<std::pair<SampleSource, double>> sources;
  if (simulatedShare > 0.0)
  {
    sources.emplace_back(MakeSimulatedPairSource(SimulatedPairs(a)), simulatedShare);
  }
  if (!sequences.empty() && simulatedShare < 1.0)
  {
    SequencePairOptions recorded;
    recorded.size = a.GetInt("cropSize");
    recorded.batchSize = a.GetInt("batchSize");
    recorded.maximumFrameGap = a.GetInt("maximumFrameGap");
    sources.emplace_back(MakeSequencePairSource(sequences, recorded), 1.0 - simulatedShare);
  }
  return MixSources(std::move(sources));
}

/** The initial model (or a fresh network of the variant), its metadata describing this run. */
Model InitialModel(const cli::Arguments & a)
{
  Model model;
  torch::manual_seed(static_cast<uint64_t>(a.GetInt("seed")));
  std::string history;
  if (a.HasValue("initialModel"))
  {
    model = LoadModel(a.GetString("initialModel"));
    model.network->train();
    history = "; continued from " + std::filesystem::path(a.GetString("initialModel")).filename().string() + " (" +
              std::to_string(model.metadata.trainingSteps) + " steps: " + model.metadata.trainingData + ")";
  }
  else
  {
    model.metadata.variant = ParseRAFTVariant(a.GetString("variant"));
    model.network = RAFT(RAFTConfiguration::For(model.metadata.variant));
  }
  model.metadata.iterations = a.GetInt("modelIterations");
  model.metadata.trainingData = Describe(a, SequencePaths(a), SimulatedShare(a)) + history;
  model.metadata.projectVersion = "0.1.0";
  model.metadata.created = CurrentTime();
  return model;
}

TrainingOptions Options(const cli::Arguments & a)
{
  TrainingOptions options;
  options.steps = a.GetInt("steps");
  options.iterations = a.GetInt("iterations");
  options.validationIterations = a.GetInt("modelIterations");
  options.learningRate = a.GetDouble("learningRate");
  options.weightDecay = a.GetDouble("weightDecay");
  options.gradientClip = a.GetDouble("gradientClip");
  options.loss.smoothnessWeight = a.GetDouble("smoothnessWeight");
  options.loss.edgeAwareness = a.GetDouble("edgeAwareness");
  options.loss.cyclic = a.GetBool("cyclicLoss");
  options.perturbedStartFraction = a.GetDouble("perturbedStartFraction");
  options.perturbedStartAmplitude = a.GetDouble("perturbedStartAmplitude");
  options.experimental.featureMatchingWeight = a.GetDouble("featureMatchingWeight");
  options.warpFlowWeight = a.GetDouble("warpFlowWeight");
  options.warpPairAmplitude = a.GetDouble("warpPairAmplitude");
  options.warpPairMinimumAmplitude = a.GetDouble("warpPairMinimumAmplitude");
  options.warpPairWarmStartFraction = a.GetDouble("warpPairWarmStartFraction");
  options.warpPairSpeckle = a.GetDouble("warpPairSpeckle");
  options.validationInterval = a.GetInt("validationInterval");
  options.checkpointInterval = a.GetInt("checkpointInterval");
  options.checkpointDirectory = a.HasValue("checkpointDirectory") ? a.GetString("checkpointDirectory") : "";
  options.logFile = a.HasValue("log") ? a.GetString("log") : "";
  options.seed = static_cast<uint64_t>(a.GetInt("seed"));
  return options;
}

/** Runs the trainer to its last step with a progress bar and the Slicer progress protocol. */
void Train(Trainer & trainer, int64_t steps)
{
  cli::ProgressReporter progress("URAFTTrain", "Unsupervised U-RAFT training");
  cli::ProgressBar bar("training", steps, std::cerr);
  double lastValidation = -1.0;
  trainer.Run([&](const TrainingProgress & step) {
    if (step.validationEPE >= 0.0)
    {
      lastValidation = step.validationEPE;
    }
    std::ostringstream status;
    status << std::fixed << std::setprecision(4) << "loss " << step.loss << " lr " << std::setprecision(6)
           << step.learningRate;
    if (lastValidation >= 0.0)
    {
      status << std::setprecision(3) << " val EPE " << lastValidation << " px";
    }
    bar.Update(step.step, status.str());
    progress.Progress(static_cast<double>(step.step) / static_cast<double>(steps));
  });
  bar.Finish();
}

int DoIt(cli::Arguments & a)
{
  CheckArguments(a);
  SetNumberOfThreads(a.GetInt("threads"));
  const TrainingOptions options = Options(a);
  // In this order: the model's initialisation follows the seed, and the validation pairs follow the model.
  SampleSource pairs = TrainingPairs(a);
  Model model = InitialModel(a);
  auto validationPairs = MakeSimulatedValidationSet(SimulatedPairs(a), a.GetInt("validationPairs"));
  Trainer trainer(std::move(model), options, std::move(pairs), std::move(validationPairs));
  if (a.GetBool("resume") && trainer.Resume())
  {
    std::cerr << "Resumed at step " << trainer.CompletedSteps() << '\n';
  }
  Train(trainer, options.steps);

  const double validation = trainer.Validate();
  Model trained = trainer.GetModel();
  trained.metadata.weightStorage = ParseWeightStorage(a.GetString("weightStorage"));
  SaveModel(trained, a.GetString("outputModel"));
  std::cout << "Validation end-point error: " << validation << " px after " << trainer.CompletedSteps() << " steps\n";
  if (a.HasValue("trainingPlot"))
  {
    PlotTrainingLog(options.logFile, a.GetString("trainingPlot"));
  }
  a.SetReturnValue("validationEndPointError", validation);
  a.SetReturnValue("completedSteps", static_cast<double>(trainer.CompletedSteps()));
  return EXIT_SUCCESS;
}

} // namespace

int
main(int argc, char * argv[])
{
  // The log and checkpoints grow during a long run, and a resumed one reads them: written as they go.
  return cli::RunModule(URAFTTrainXML, argc, argv, DoIt, cli::OutputCommit::AsWritten);
}
