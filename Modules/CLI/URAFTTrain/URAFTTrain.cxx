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

} // namespace

int
main(int argc, char * argv[])
{
  return cli::RunModule(URAFTTrainXML, argc, argv, [](cli::Arguments & a) {
    const int64_t crop = a.GetInt("cropSize");
    if (crop % 8 != 0)
    {
      throw cli::UsageError("--cropSize must be a multiple of 8");
    }
    const auto outputModel = a.GetString("outputModel");
    const auto weightStorage = ParseWeightStorage(a.GetString("weightStorage"));
    if (a.HasValue("trainingPlot") && !a.HasValue("log"))
    {
      throw cli::UsageError("--trainingPlot needs --log");
    }
    if (a.GetDouble("warpPairMinimumAmplitude") > a.GetDouble("warpPairAmplitude"))
    {
      throw cli::UsageError("--warpPairMinimumAmplitude must not exceed --warpPairAmplitude");
    }
    SetNumberOfThreads(a.GetInt("threads"));

    const auto sequencePaths = a.HasValue("trainingSequences") ? a.GetStringVector("trainingSequences")
                                                               : std::vector<std::string>{};
    std::vector<ImageSequence> sequences;
    for (const auto & path : sequencePaths)
    {
      sequences.push_back(ReadSequence(path, 0.0, 2));
    }
    const double simulatedShare = sequences.empty() ? 1.0 : a.GetDouble("simulatedFraction");

    SimulatedPairOptions simulated;
    simulated.size = crop;
    simulated.batchSize = a.GetInt("batchSize");
    std::vector<std::pair<SampleSource, double>> sources;
    if (simulatedShare > 0.0)
    {
      sources.emplace_back(MakeSimulatedPairSource(simulated), simulatedShare);
    }
    if (!sequences.empty() && simulatedShare < 1.0)
    {
      SequencePairOptions recorded;
      recorded.size = crop;
      recorded.batchSize = a.GetInt("batchSize");
      recorded.maximumFrameGap = a.GetInt("maximumFrameGap");
      sources.emplace_back(MakeSequencePairSource(sequences, recorded), 1.0 - simulatedShare);
    }

    Model model;
    torch::manual_seed(static_cast<uint64_t>(a.GetInt("seed")));
    if (a.HasValue("initialModel"))
    {
      model = LoadModel(a.GetString("initialModel"));
      model.network->train();
    }
    else
    {
      model.metadata.variant = ParseRAFTVariant(a.GetString("variant"));
      model.network = RAFT(RAFTConfiguration::For(model.metadata.variant));
    }
    model.metadata.iterations = a.GetInt("modelIterations");
    std::string history;
    if (a.HasValue("initialModel"))
    {
      history = "; continued from " + std::filesystem::path(a.GetString("initialModel")).filename().string() + " (" +
                std::to_string(model.metadata.trainingSteps) + " steps: " + model.metadata.trainingData + ")";
    }
    model.metadata.trainingData = Describe(a, sequencePaths, simulatedShare) + history;
    model.metadata.projectVersion = "0.1.0";
    model.metadata.created = CurrentTime();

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
    options.featureMatchingWeight = a.GetDouble("featureMatchingWeight");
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

    Trainer trainer(model,
                    options,
                    MixSources(std::move(sources)),
                    MakeSimulatedValidationSet(simulated, a.GetInt("validationPairs")));
    if (a.GetBool("resume"))
    {
      if (options.checkpointDirectory.empty())
      {
        throw cli::UsageError("--resume needs --checkpointDirectory");
      }
      if (trainer.Resume())
      {
        std::cerr << "Resumed at step " << trainer.CompletedSteps() << '\n';
      }
    }

    cli::ProgressReporter progress("URAFTTrain", "Unsupervised U-RAFT training");
    cli::ProgressBar bar("training", options.steps, std::cerr);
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
      progress.Progress(static_cast<double>(step.step) / static_cast<double>(options.steps));
    });
    bar.Finish();

    const double validation = trainer.Validate();
    Model trained = trainer.GetModel();
    trained.metadata.weightStorage = weightStorage;
    SaveModel(trained, outputModel);
    std::cout << "Validation end-point error: " << validation << " px after " << trainer.CompletedSteps() << " steps\n";
    if (a.HasValue("trainingPlot"))
    {
      PlotTrainingLog(options.logFile, a.GetString("trainingPlot"));
    }
    a.SetReturnValue("validationEndPointError", validation);
    a.SetReturnValue("completedSteps", static_cast<double>(trainer.CompletedSteps()));
    return EXIT_SUCCESS;
  },
  cli::OutputCommit::AsWritten); // the log and checkpoints grow during a long run, and a resumed one reads them
}
