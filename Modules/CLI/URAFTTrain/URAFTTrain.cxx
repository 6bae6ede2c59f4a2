// Unsupervised training of a U-RAFT network on recorded and simulated ultrasound.

#include "URAFTTrainXMLDescription.h"
#include "URAFTTrainingPlot.h"
#include "URAFTTrainingSources.h"

#include "uraftCommandLine.h"
#include "uraftDistributedTraining.h"
#include "uraftFlowEstimator.h"
#include "uraftProgressReporter.h"
#include "uraftTrainer.h"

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

/** What the model's metadata says of a run's data and settings. */
std::string
Describe(const cli::Arguments & a, const std::string & data)
{
  std::ostringstream text;
  text << data << "; steps " << a.GetInt("steps") << ", batch " << a.GetInt("batchSize") << ", crop "
       << a.GetInt("cropSize") << ", seed " << a.GetInt("seed");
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
  if (a.HasValue("dataset") && a.HasValue("trainingSequences"))
  {
    throw cli::UsageError("--dataset replaces --trainingSequences: give one of them");
  }
  if (a.HasValue("exportDataset") == a.HasValue("outputModel"))
  {
    throw cli::UsageError("give --outputModel to train, or --exportDataset to write the training pairs");
  }
  if (a.HasValue("trainingPlot") && !CanPlotTraining())
  {
    throw cli::UsageError("this network-only build draws no --trainingPlot (it needs OpenCV)");
  }
}

/** The torchrun variables, overridden by the flags given. */
DistributedSettings
Distributed(const cli::Arguments & a)
{
  auto settings = DistributedSettingsFromEnvironment();
  if (a.HasValue("masterAddress"))
  {
    settings.masterAddress = a.GetString("masterAddress");
  }
  for (const auto & [flag, value] : { std::pair{ "masterPort", &settings.masterPort },
                                      std::pair{ "worldSize", &settings.worldSize }, std::pair{ "rank", &settings.rank },
                                      std::pair{ "localRank", &settings.localRank } })
  {
    if (a.HasValue(flag))
    {
      *value = static_cast<int>(a.GetInt(flag));
    }
  }
  settings.timeout = std::chrono::seconds(a.GetInt("distributedTimeout"));
  try
  {
    CheckDistributedSettings(settings);
  }
  catch (const std::invalid_argument & error)
  {
    throw cli::UsageError(error.what());
  }
  return settings;
}

/** --device, on the CUDA device of the local rank. */
torch::Device
TrainingDevice(const cli::Arguments & a, const DistributedSettings & distributed)
{
  const torch::Device device = ParseDevice(a.GetString("device"));
  if (device.is_cpu())
  {
    return device;
  }
  if (distributed.localRank >= static_cast<int>(torch::cuda::device_count()))
  {
    throw std::runtime_error("--device cuda: local rank " + std::to_string(distributed.localRank) + " has no device (" +
                             std::to_string(torch::cuda::device_count()) + " here)");
  }
  return torch::Device(torch::kCUDA, static_cast<torch::DeviceIndex>(distributed.localRank));
}

/** Pairs of an exported data set; its validation pairs, or as many as --validationPairs asks. */
TrainingInputs
DatasetInputs(const cli::Arguments & a)
{
  auto dataset = ReadTrainingDataset(a.GetString("dataset"));
  TrainingInputs inputs;
  try
  {
    inputs.pairs = MakeDatasetSource(dataset, RecordedPairs(a));
  }
  catch (const std::invalid_argument & error)
  {
    throw cli::UsageError(a.GetString("dataset") + ": " + error.what());
  }
  const auto count = std::min<std::size_t>(dataset.validation.size(), static_cast<std::size_t>(a.GetInt("validationPairs")));
  inputs.validation.assign(dataset.validation.begin(), dataset.validation.begin() + static_cast<std::ptrdiff_t>(count));
  inputs.description = "data set " + std::filesystem::path(a.GetString("dataset")).filename().string() + " (" +
                       dataset.description + ")";
  return inputs;
}

/** The initial model (or a fresh network of the variant), its metadata describing this run but its data. */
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
  model.metadata.trainingData = history; // after the run's own description, once its data are known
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
  options.loss.censusWeight = a.GetDouble("censusWeight");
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
  if (a.HasValue("exportDataset"))
  {
    WriteTrainingDataset(ExportableDataset(a), a.GetString("exportDataset"));
    return EXIT_SUCCESS;
  }
  const DistributedSettings distributed = Distributed(a);
  TrainingOptions options = Options(a);
  options.device = TrainingDevice(a, distributed);
  // In this order: the model's initialisation follows the seed, and the validation pairs follow the model.
  Model model;
  TrainingInputs inputs;
  if (a.HasValue("dataset"))
  {
    inputs = DatasetInputs(a);
    model = InitialModel(a);
  }
  else
  {
    inputs = RecordedAndSimulatedInputs(a, [&] { model = InitialModel(a); });
  }
  model.metadata.trainingData = Describe(a, inputs.description) + model.metadata.trainingData;
  Trainer trainer(std::move(model), options, std::move(inputs.pairs), std::move(inputs.validation));
  if (distributed.IsDistributed())
  {
    trainer.SetCommunicator(JoinProcessGroup(distributed));
    std::cerr << "Rank " << distributed.rank << " of " << distributed.worldSize << " joined the run at "
              << distributed.masterAddress << ':' << distributed.masterPort << '\n';
  }
  if (a.GetBool("resume") && trainer.Resume())
  {
    std::cerr << "Resumed at step " << trainer.CompletedSteps() << '\n';
  }
  Train(trainer, options.steps);
  if (!trainer.IsLeader())
  {
    return EXIT_SUCCESS; // rank 0 writes the model, the plot and the results
  }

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

uraft::SequencePairOptions
RecordedPairs(const uraft::cli::Arguments & a)
{
  uraft::SequencePairOptions recorded;
  recorded.size = a.GetInt("cropSize");
  recorded.batchSize = a.GetInt("batchSize");
  recorded.maximumFrameGap = a.GetInt("maximumFrameGap");
  return recorded;
}

int
main(int argc, char * argv[])
{
  // The log and checkpoints grow during a long run, and a resumed one reads them: written as they go.
  return cli::RunModule(URAFTTrainXML, argc, argv, DoIt, cli::OutputCommit::AsWritten);
}
