// Benchmark of the registration methods on data with exact ground truth: accuracy, speed and peak memory, written
// as Markdown, CSV and an accuracy-versus-time plot; and the memory curve of one U-RAFT forward pass.

#include "URAFTBenchmarkXMLDescription.h"

#include "uraftBenchmarkData.h"
#include "uraftBenchmarkMethods.h"
#include "uraftBenchmarkReport.h"

#include "uraftCommandLine.h"
#include "uraftConfidenceCalibration.h"
#include "uraftConfidenceEstimator.h"
#include "uraftFlowEstimator.h"
#include "uraftModelFile.h"
#include "uraftRegistrationMetrics.h"
#include "uraftURAFTSettingsArguments.h"

#include "itkMultiThreaderBase.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#ifndef URAFT_SHARED_DATA_DIR
#  define URAFT_SHARED_DATA_DIR ""
#endif

namespace
{

using namespace uraft;
using namespace uraft::benchmark;
using Clock = std::chrono::steady_clock;

double
Seconds(Clock::time_point since)
{
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// ---- Memory of this process

/** A "VmXXX:  n kB" line of /proc/self/status, in MB; NaN when unreadable. */
double
StatusMB(const std::string & key)
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.compare(0, key.size() + 1, key + ":") == 0)
    {
      return std::stod(line.substr(key.size() + 1)) / 1024.0;
    }
  }
  return NotMeasured;
}

/** Resets VmHWM to the current resident size (Linux >= 4.0); returns false where that is not possible. */
bool
ResetPeakMemory()
{
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  clear.flush();
  return static_cast<bool>(clear);
}

/** Measures the peak resident memory of `work` above the resident size when it starts. */
class PeakMemory
{
public:
  PeakMemory()
    : m_Start(StatusMB("VmRSS"))
  {
    ResetPeakMemory();
  }
  double MB() const { return std::max(0.0, StatusMB("VmHWM") - m_Start); }

private:
  double m_Start;
};

// ---- Child processes

/** Runs `work` in a forked child (or here, when !isolate) and returns what it produced: key=value lines. An
 *  exception or a crash of the child becomes "status=failed: ...". The parent process never uses LibTorch or
 *  OpenCV's thread pools before forking, so each child starts them clean. */
std::string
RunIsolated(const std::function<std::string()> & work, bool isolate)
{
  auto guarded = [&]() -> std::string {
    try
    {
      return work();
    }
    catch (const std::exception & error)
    {
      std::string message = error.what();
      std::replace(message.begin(), message.end(), '\n', ' ');
      return "status=failed: " + message + "\n";
    }
  };
  if (!isolate)
  {
    return guarded();
  }
  std::cout.flush();
  int channel[2];
  if (::pipe(channel) != 0)
  {
    throw std::runtime_error("cannot create a pipe");
  }
  const pid_t child = ::fork();
  if (child < 0)
  {
    throw std::runtime_error("cannot fork");
  }
  if (child == 0)
  {
    ::close(channel[0]);
    const std::string text = guarded();
    size_t written = 0;
    while (written < text.size())
    {
      const auto n = ::write(channel[1], text.data() + written, text.size() - written);
      if (n <= 0)
      {
        break;
      }
      written += static_cast<size_t>(n);
    }
    ::close(channel[1]);
    std::cout.flush();
    ::_exit(0);
  }
  ::close(channel[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = ::read(channel[0], buffer, sizeof buffer)) > 0;)
  {
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(channel[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (WIFSIGNALED(status))
  {
    return "status=failed: the run was ended by signal " + std::to_string(WTERMSIG(status)) +
           (WTERMSIG(status) == SIGKILL ? " (out of memory?)" : "") + "\n";
  }
  return text.empty() ? "status=failed: no result\n" : text;
}

// ---- One method on one data set

void
SetMethodThreads(int threads)
{
  cv::setNumThreads(threads);
  uraft::SetNumberOfThreads(threads);
}

Result
Evaluate(const std::string & key, const MethodSettings & settings, const Dataset & dataset, bool warmStart,
         const std::optional<ConfidenceEstimator> & confidence)
{
  SetMethodThreads(settings.registration.uraft.threads);
  auto method = CreateMethod(key, settings);
  Result result;
  result.method = key;
  result.dataset = dataset.name;
  result.source = dataset.source;
  const auto region = EvaluationRegion(dataset.pairs.front().fixed);

  PeakMemory memory;
  // Untimed warm-up: lazy initialisation of the libraries (thread pools, kernels) is not a per-frame cost.
  method->Register(dataset.pairs.front().fixed, dataset.pairs.front().moving, nullptr);

  double epeMm = 0.0, epePixels = 0.0, residual = 0.0, motion = 0.0, folding = 0.0, seconds = 0.0;
  std::vector<double> signal{ 0.0 }; // frame 0 does not move
  DisplacementFieldType::Pointer previous;
  ConfidenceCalibration calibration;
  for (const auto & pair : dataset.pairs)
  {
    const DisplacementFieldType * initial = warmStart && dataset.sequence && method->WarmStarts() ? previous.GetPointer()
                                                                                                  : nullptr;
    const auto start = Clock::now();
    DisplacementFieldType::Pointer field = method->Register(pair.fixed, pair.moving, initial);
    seconds += Seconds(start);
    epeMm += MeanEndPointError(field, pair.truth, region);
    epePixels += MeanEndPointErrorPixels(field, pair.truth, region);
    residual += ResidualMotion(pair.truth, field, region);
    motion += MeanDisplacementMagnitude(pair.truth, region);
    folding += FoldingPercentage(field, region);
    if (confidence)
    {
      // Every 16th pixel keeps the ranking of a 40-pair data set to about 10^5 samples.
      calibration.Add(RegistrationConfidence(*method, pair.fixed, pair.moving, field, *confidence), field, pair.truth,
                      region, 16);
    }
    if (dataset.sequence)
    {
      signal.push_back(MeanAxialDisplacement(field, region));
    }
    previous = field;
  }
  const double n = static_cast<double>(dataset.pairs.size());
  result.frames = dataset.pairs.size();
  result.endPointErrorMm = epeMm / n;
  result.endPointErrorPixels = epePixels / n;
  result.trueMotionMm = motion / n;
  result.residualReduction = motion > 0.0 ? 100.0 * (1.0 - residual / motion) : NotMeasured;
  result.folding = folding / n;
  result.millisecondsPerFrame = 1000.0 * seconds / n;
  result.framesPerSecond = seconds > 0.0 ? n / seconds : NotMeasured;
  result.peakMemoryMB = memory.MB();
  if (confidence)
  {
    result.confidenceRankCorrelation = calibration.RankCorrelation();
    result.confidentErrorRatio = calibration.ConfidentErrorRatio();
  }
  if (dataset.sequence)
  {
    // No peak in the band (too short a sequence): not measured rather than an error of the whole rate.
    const double rate = RespirationRate(signal, dataset.frameRate);
    result.trueRespirationRate = dataset.trueRate;
    if (rate > 0.0)
    {
      result.respirationRate = rate;
      result.respirationRateError = std::abs(rate - dataset.trueRate);
    }
  }
  return result;
}

// ---- Memory curve

MemoryPoint
MeasureForwardPass(int size, CorrelationMode mode, const std::filesystem::path & modelPath,
                   const MethodSettings & settings)
{
  SetMethodThreads(settings.registration.uraft.threads);
  Model model;
  if (!modelPath.empty())
  {
    model = LoadModel(modelPath);
  }
  else
  {
    torch::manual_seed(0);
    model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
    model.metadata.iterations = 12;
  }
  FlowEstimator estimator(model, ParseDevice(settings.registration.uraft.device));
  estimator.SetPrecision(settings.registration.uraft.precision);
  estimator.SetMemoryBudget(1e12);
  estimator.SetCorrelationMode(mode);
  estimator.SetIterations(static_cast<int>(settings.registration.uraft.iterations));
  torch::manual_seed(1);
  const auto fixed = torch::rand({ size, size }) * 255.0;
  const auto moving = torch::roll(fixed, { 3, -2 }, { 0, 1 });

  MemoryPoint point;
  point.size = size;
  point.mode = ToString(mode);
  point.correlationEstimateMB = estimator.CorrelationMemoryBytes(size, size) / 1e6;
  PeakMemory memory;
  const auto start = Clock::now();
  estimator.Estimate(fixed, moving);
  point.milliseconds = 1000.0 * Seconds(start);
  point.peakMemoryMB = memory.MB();
  return point;
}

std::string
Join(const std::vector<std::string> & values, const std::string & separator)
{
  std::string text;
  for (const auto & value : values)
  {
    text += (text.empty() ? "" : separator) + value;
  }
  return text;
}

std::string
Fixed(double value, int decimals)
{
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(decimals);
  text << value;
  return text.str();
}

int
RunBenchmark(cli::Arguments & a)
{
  const auto runStart = Clock::now();
  const std::filesystem::path output = a.GetString("outputDirectory");
  std::filesystem::create_directories(output);

  const int threads = a.GetInt("threads") > 0 ? a.GetInt("threads")
                                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  const bool isolate = a.GetBool("isolate");
  const bool warmStart = a.GetBool("warmStart");
  std::optional<ConfidenceEstimator> confidence;
  if (a.GetBool("confidence"))
  {
    confidence = a.GetBool("forwardBackwardConfidence")
      ? ConfidenceEstimator()
      : ConfidenceEstimator::Learned(a.HasValue("confidenceModel") ? a.GetString("confidenceModel") : "");
  }

  MethodSettings settings;
  settings.registration.uraft = cli::ReadURAFTSettings(a); // the device is checked where the networks load, in the forked runs
  settings.registration.uraft.threads = threads;
  settings.fullModel = a.HasValue("fullModel") ? std::filesystem::path(a.GetString("fullModel"))
                                                : ShippedModelPath(ShippedFullModelFileName);
  settings.registration.scratchDirectory = output;
  const URAFTSettings resolved = settings.registration.uraft.Resolve();

  // Methods, in the report's order.
  auto requested = a.GetStringVector("methods");
  for (const auto & key : requested)
  {
    const auto & known = KnownMethods();
    if (std::none_of(known.begin(), known.end(), [&](const MethodName & m) { return m.key == key; }))
    {
      std::vector<std::string> keys;
      for (const auto & m : known)
      {
        keys.push_back(m.key);
      }
      throw cli::UsageError("unknown method '" + key + "' in --methods (expected " + Join(keys, ", ") + ")");
    }
  }
  std::vector<std::string> methods;
  for (const auto & m : KnownMethods())
  {
    if (std::find(requested.begin(), requested.end(), m.key) != requested.end())
    {
      methods.push_back(m.key);
    }
  }
  auto datasetNames = a.GetStringVector("datasets");
  for (const auto & name : datasetNames)
  {
    if (name != "lung" && name != "liver" && name != "recordings")
    {
      throw cli::UsageError("unknown data set '" + name + "' in --datasets (expected lung, liver, recordings)");
    }
  }
  auto wants = [&](const std::string & name) {
    return std::find(datasetNames.begin(), datasetNames.end(), name) != datasetNames.end();
  };

  ReportContext context;
  context.settings.push_back("threads: " + std::to_string(threads) + " (ITK, LibTorch, OpenCV), each run in " +
                             (isolate ? "its own child process" : "this process"));
  context.settings.push_back(std::string("warm start in sequences: ") + (warmStart ? "on" : "off"));
  context.settings.push_back("U-RAFT device: " + settings.registration.uraft.device);
  context.settings.push_back("U-RAFT refinement of the network's fields: " + Describe(settings.registration.uraft.fieldRefinement));
  const bool automaticScale = settings.registration.uraft.networkScale == URAFTSettings::AutomaticNetworkScale;
  context.settings.push_back("U-RAFT networks run at " + Fixed(resolved.networkScale, 2) +
                             " of the frames' resolution" + (automaticScale ? " (the default)" : ""));
  const bool automaticPasses = settings.registration.uraft.residualPasses == URAFTSettings::AutomaticResidualPasses;
  context.settings.push_back("U-RAFT residual passes: " + std::to_string(resolved.residualPasses) +
                             (resolved.residualPasses > 0 ? " at twice the frames' resolution" : "") +
                             (automaticPasses ? " (the default)" : ""));
  context.settings.push_back("U-RAFT precision: " + a.GetString("precision") +
                             (settings.registration.uraft.precision == InferencePrecision::Auto
                                ? std::string(CPUHasNativeBFloat16() ? " (bfloat16: " : " (float32: no ") +
                                    "native bfloat16 on this CPU)"
                                : std::string()));
  if (const auto path = SmallModelPath(settings); !path.empty())
  {
    context.notes["uraftSmall"] = "model " + path.string();
  }
  if (!settings.fullModel.empty())
  {
    context.notes["uraftFull"] = "model " + settings.fullModel.string();
  }
  context.notes["demons"] = context.notes["symmetricDemons"] = context.notes["diffeomorphicDemons"] =
    "RegisterWithDemons defaults (3 levels, 50/30/20 iterations, field smoothing 2 px, histogram matching)";
  context.notes["dis"] = "cv::DISOpticalFlow, PRESET_MEDIUM, calc(fixed, moving)";
  context.notes["farneback"] = "cv::calcOpticalFlowFarneback(fixed, moving), pyramid 0.5 x 4, window 21 (Gaussian), "
                               "5 iterations, poly_n 7, poly_sigma 1.5";
  context.notes["elastix"] = "B-spline, 3 resolutions, final grid 16 px, normalized correlation, 250 iterations "
                             "(time includes process start and file I/O)";

  // ---- Data (built here, shared with every child)
  std::vector<Dataset> datasets;
  const auto seed = static_cast<std::uint64_t>(a.GetInt("seed"));
  SimulationSettings simulation;
  simulation.size = static_cast<unsigned>(a.GetInt("size"));
  simulation.spacing = a.GetDouble("spacing");
  simulation.frames = static_cast<unsigned>(a.GetInt("frames"));
  simulation.frameRate = a.GetDouble("frameRate");
  simulation.outOfPlane = a.GetDouble("outOfPlane");
  for (const std::string tissue : { "lung", "liver" })
  {
    if (wants(tissue))
    {
      const auto start = Clock::now();
      datasets.push_back(SimulatedDataset(tissue, simulation, tissue == std::string("lung") ? seed : seed + 1));
      std::cout << "Simulated " << tissue << " (" << datasets.back().pairs.size() + 1 << " frames) in "
                << Fixed(Seconds(start), 1) << " s" << std::endl;
    }
  }
  if (wants("recordings"))
  {
    const std::filesystem::path folder =
      a.HasValue("dataDirectory") && !a.GetString("dataDirectory").empty() ? a.GetString("dataDirectory")
                                                                           : URAFT_SHARED_DATA_DIR;
    const auto files = FindRecordings(folder);
    if (files.empty())
    {
      std::cout << "No recordings (*.igs.mha) in " << folder << ": skipping the recorded data" << std::endl;
      context.datasets.push_back("recordings: none found in " + folder.string() + " (skipped)");
    }
    RecordingSettings recording;
    recording.size = static_cast<unsigned>(a.GetInt("recordingSize"));
    recording.frames = static_cast<unsigned>(a.GetInt("recordingFrames"));
    recording.motion.maximumDisplacement = a.GetDouble("recordingDisplacement");
    for (size_t i = 0; i < files.size(); ++i)
    {
      const auto start = Clock::now();
      try
      {
        datasets.push_back(RecordingDataset(files[i], recording, seed + 2 + 1000 * i));
        std::cout << "Prepared " << datasets.back().description << " in " << Fixed(Seconds(start), 1) << " s"
                  << std::endl;
      }
      catch (const std::exception & error)
      {
        std::cout << "Skipping " << files[i] << ": " << error.what() << std::endl;
        context.datasets.push_back(files[i].filename().string() + ": skipped (" + error.what() + ")");
      }
    }
  }
  for (const auto & dataset : datasets)
  {
    std::string line = dataset.name + ": " + dataset.description;
    if (dataset.sequence)
    {
      line += "; true respiration rate " + Fixed(dataset.trueRate, 2) + " breaths/min (" +
              (dataset.truthSignalRate > 0.0
                 ? "the rate estimator finds " + Fixed(dataset.truthSignalRate, 2) + " in the ground-truth fields)"
                 : "too short for the rate estimator: no peak in the ground-truth fields)");
    }
    context.datasets.push_back(line);
  }

  // ---- Methods on every data set
  std::vector<Result> results;
  for (const auto & key : methods)
  {
    const auto why = Unavailability(key, settings);
    if (!why.empty())
    {
      std::cout << MethodLabel(key) << ": " << why << std::endl;
      context.notes[key] = why;
      continue;
    }
    for (const auto & dataset : datasets)
    {
      const auto start = Clock::now();
      auto result = Result::Deserialize(
        RunIsolated([&] { return Evaluate(key, settings, dataset, warmStart, confidence).Serialize(); }, isolate));
      result.method = key;
      result.dataset = dataset.name;
      result.source = dataset.source;
      std::cout << MethodLabel(key) << " on " << dataset.name << ": ";
      if (result.status == "ok")
      {
        std::cout << "EPE " << Fixed(result.endPointErrorPixels, 2) << " px, " << Fixed(result.millisecondsPerFrame, 1)
                  << " ms/frame, peak " << Fixed(result.peakMemoryMB, 0) << " MB";
      }
      else
      {
        std::cout << result.status;
      }
      std::cout << " (" << Fixed(Seconds(start), 1) << " s)" << std::endl;
      results.push_back(result);
    }
  }
  std::vector<Result> report;
  std::vector<Result> summaries;
  for (const auto & key : methods)
  {
    auto summary = Summarize(key, results);
    if (const auto why = Unavailability(key, settings); !why.empty())
    {
      summary.status = why;
    }
    summaries.push_back(summary);
  }
  report = summaries;
  report.insert(report.end(), results.begin(), results.end());

  // ---- Memory curve of one forward pass
  std::vector<MemoryPoint> memory;
  if (a.GetBool("memoryCurve"))
  {
    const auto modelPath = SmallModelPath(settings);
    context.memoryCurveModel =
      modelPath.empty() ? "Untrained U-RAFT small network (no model file found; memory does not depend on the "
                          "weights), " + std::to_string(settings.registration.uraft.iterations > 0 ? settings.registration.uraft.iterations : 12) +
                            " iterations, one frame pair, " + std::to_string(threads) + " threads."
                        : "Model " + modelPath.string() + ", one frame pair, " + std::to_string(threads) +
                            " threads; peak = VmHWM above the resident size before the pass.";
    for (int size : a.GetIntVector("memoryCurveSizes"))
    {
      for (auto mode : { CorrelationMode::AllPairs, CorrelationMode::OnDemand })
      {
        auto point = MemoryPoint::Deserialize(RunIsolated(
          [&] { return MeasureForwardPass(size, mode, modelPath, settings).Serialize(); },
          isolate));
        point.size = size;
        point.mode = ToString(mode);
        std::cout << "U-RAFT forward pass " << size << "x" << size << ", " << point.mode << ": ";
        if (point.status == "ok")
        {
          std::cout << Fixed(point.peakMemoryMB, 0) << " MB peak, " << Fixed(point.milliseconds, 0) << " ms";
        }
        else
        {
          std::cout << point.status;
        }
        std::cout << std::endl;
        memory.push_back(point);
      }
    }
  }

  // ---- Report
  for (auto note = context.notes.begin(); note != context.notes.end();)
  {
    note = std::find(methods.begin(), methods.end(), note->first) == methods.end() ? context.notes.erase(note)
                                                                                  : std::next(note);
  }
  context.settings.push_back("total run time: " + Fixed(Seconds(runStart), 0) + " s");
  WriteCSV(report, output / "benchmark.csv");
  if (!memory.empty())
  {
    WriteMemoryCSV(memory, output / "memory.csv");
  }
  WriteAccuracyTimePlot(summaries, output / "accuracy-vs-time.png");
  const auto markdown = MarkdownReport(report, memory, context);
  {
    std::ofstream file(output / "benchmark.md");
    file << markdown;
    if (!file)
    {
      throw std::runtime_error("cannot write " + (output / "benchmark.md").string());
    }
  }
  std::cout << "\n" << markdown << "\nWritten to " << output << std::endl;
  return 0;
}

} // namespace

int
main(int argc, char * argv[])
{
  return cli::RunModule(URAFTBenchmarkXML, argc, argv, RunBenchmark);
}
