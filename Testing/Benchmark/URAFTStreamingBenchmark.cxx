// Peak memory of RespiratoryMotionCompensation against the length of the sequence: a simulated breath is repeated
// into sequences of each frame count, each is compensated by the module in a child process, and the child's peak
// resident memory (wait4's ru_maxrss) and time are written as CSV and plotted. The sequences are simulated in a
// child of their own, so that this process stays small: a child's peak counts what it inherits before exec.

#include "URAFTStreamingBenchmarkXMLDescription.h"

#include "uraftChart.h"
#include "uraftCommandLine.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSequenceFrameWriter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace
{

using namespace uraft;
namespace fs = std::filesystem;

struct Run
{
  int frames = 0;
  double seconds = 0.0;
  double peakMB = 0.0;
};

/** Writes `frames` frames, the simulated ones repeated, at `frameRate`, as an uncompressed 8-bit sequence. */
void WriteRepeatedSequence(const ImageSequence & breath, int frames, double frameRate, const fs::path & path)
{
  std::vector<double> timestamps(static_cast<std::size_t>(frames));
  for (std::size_t i = 0; i < timestamps.size(); ++i)
  {
    timestamps[i] = static_cast<double>(i) / frameRate;
  }
  SequenceFrameWriter writer(path, breath.frames.front(), timestamps, SequenceFrameWriter::Pixel::UInt8);
  for (std::size_t i = 0; i < timestamps.size(); ++i)
  {
    writer.WriteFrame(i, breath.frames[i % breath.frames.size()]);
  }
  writer.Commit();
}

/** Waits for `child` and returns its resource usage; throws std::runtime_error naming `what` unless it succeeded. */
rusage WaitFor(pid_t child, const std::string & what)
{
  int status = 0;
  rusage usage{};
  if (::wait4(child, &status, 0, &usage) != child)
  {
    throw std::runtime_error("lost the child process of " + what);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
  {
    throw std::runtime_error(what + " failed (" +
                             (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                                : "signal " + std::to_string(WTERMSIG(status))) +
                             ")");
  }
  return usage;
}

/** Writes the simulated sequence of every count in a child process, so that the simulation's memory is not this
 *  process's. */
void WriteSequences(const RespiratorySimulationParameters & simulation, const std::vector<int> & counts,
                    const std::vector<fs::path> & paths)
{
  const pid_t child = ::fork();
  if (child < 0)
  {
    throw std::runtime_error("cannot fork");
  }
  if (child == 0)
  {
    try
    {
      const ImageSequence breath = SimulateRespiratoryUltrasound(simulation).sequence;
      for (std::size_t k = 0; k < counts.size(); ++k)
      {
        WriteRepeatedSequence(breath, counts[k], simulation.frameRate, paths[k]);
      }
      ::_exit(0);
    }
    catch (const std::exception & error)
    {
      std::cerr << "Error: " << error.what() << std::endl;
      ::_exit(1);
    }
  }
  WaitFor(child, "the simulation");
}

/** Runs `arguments` (the program first) with its output sent to `log`; returns its time and peak resident memory. */
Run RunModuleProcess(const std::vector<std::string> & arguments, const fs::path & log)
{
  std::vector<char *> argv;
  for (const auto & argument : arguments)
  {
    argv.push_back(const_cast<char *>(argument.c_str()));
  }
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t child = ::fork();
  if (child < 0)
  {
    throw std::runtime_error("cannot fork");
  }
  if (child == 0)
  {
    if (std::freopen(log.c_str(), "w", stdout) && ::dup2(::fileno(stdout), STDERR_FILENO) >= 0)
    {
      ::execv(argv.front(), argv.data());
    }
    ::_exit(127);
  }
  const rusage usage = WaitFor(child, arguments.front() + " (see " + log.string() + ")");
  Run run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peakMB = static_cast<double>(usage.ru_maxrss) / 1024.0; // kB on Linux
  return run;
}

/** This process's resident memory (MB), which a child's peak includes at most. */
double ResidentMB()
{
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
  {
    if (line.rfind("VmRSS:", 0) == 0)
    {
      return std::stod(line.substr(6)) / 1024.0;
    }
  }
  return 0.0;
}

void WriteCSV(const std::vector<Run> & runs, double frameMB, const fs::path & path)
{
  std::ofstream file(path);
  file << "frames,seconds,framesPerSecond,peakMB,inputMB\n";
  for (const Run & run : runs)
  {
    file << run.frames << ',' << run.seconds << ',' << run.frames / run.seconds << ',' << run.peakMB << ','
         << run.frames * frameMB << '\n';
  }
  if (!file)
  {
    throw std::runtime_error("cannot write " + path.string());
  }
}

void WritePlot(const std::vector<Run> & runs, double frameMB, const fs::path & path)
{
  std::vector<double> frames, peaks, inputs;
  for (const Run & run : runs)
  {
    frames.push_back(run.frames);
    peaks.push_back(run.peakMB);
    inputs.push_back(run.frames * frameMB);
  }
  const double top =
    std::max({ *std::max_element(peaks.begin(), peaks.end()), *std::max_element(inputs.begin(), inputs.end()), 1.0 }) *
    1.15;
  plot::Chart chart("RespiratoryMotionCompensation: peak memory against sequence length",
                    { "frames", 0.0, frames.back() * 1.05 }, { "MB", 0.0, top });
  chart.Line(frames, inputs, plot::LightBlue, "size of the frames (8 bit)", 1);
  chart.Line(frames, peaks, plot::Blue, "peak resident memory");
  chart.Points(frames, peaks, plot::Blue);
  plot::WritePNG(chart.Finish(), path);
}

} // namespace

int main(int argc, char * argv[])
{
  return cli::RunModule(URAFTStreamingBenchmarkXML, argc, argv, [](cli::Arguments & a) {
    std::vector<int> counts = a.GetIntVector("frameCounts");
    const std::vector<int> size = a.GetIntVector("frameSize");
    if (counts.empty() || *std::min_element(counts.begin(), counts.end()) < 2)
    {
      throw std::invalid_argument("--frameCounts needs counts of at least 2 frames");
    }
    if (size.size() != 2 || size[0] < 16 || size[1] < 16)
    {
      throw std::invalid_argument("--frameSize needs a width and a height of at least 16 pixels");
    }
    std::sort(counts.begin(), counts.end());
    const fs::path folder = a.GetString("outputDirectory");
    fs::create_directories(folder);
    const fs::path module = fs::canonical("/proc/self/exe").parent_path() / "RespiratoryMotionCompensation";
    if (!fs::exists(module))
    {
      throw std::runtime_error("no RespiratoryMotionCompensation beside this program (" + module.string() + ")");
    }

    RespiratorySimulationParameters simulation;
    simulation.width = static_cast<unsigned>(size[0]);
    simulation.height = static_cast<unsigned>(size[1]);
    simulation.frameRate = a.GetDouble("frameRate");
    simulation.respirationRate = 15.0;
    simulation.cycleVariability = 0.0; // one breath, repeated without a seam
    simulation.startPhase = 0.0;
    simulation.numberOfFrames = static_cast<unsigned>(std::lround(simulation.frameRate * 60.0 / 15.0));
    simulation.seed = 2024;
    const fs::path scratch = folder / "scratch";
    fs::create_directories(scratch);
    std::vector<fs::path> inputs;
    for (const int frames : counts)
    {
      inputs.push_back(scratch / ("sequence-" + std::to_string(frames) + ".igs.mha"));
    }
    std::cout << "simulating one breath of " << simulation.numberOfFrames << " frames of " << size[0] << " x "
              << size[1] << " and writing the sequences" << std::endl;
    // The sequences take gigabytes: they go, whatever happens.
    struct ScratchRemoval
    {
      fs::path folder;
      ~ScratchRemoval()
      {
        std::error_code ignored;
        fs::remove_all(folder, ignored);
      }
    } removal{ scratch };
    WriteSequences(simulation, counts, inputs);
    std::cout << "this process: " << ResidentMB() << " MB resident (included at most in each peak)" << std::endl;
    const double frameMB = static_cast<double>(size[0]) * size[1] / 1e6;

    std::vector<Run> runs;
    for (std::size_t k = 0; k < counts.size(); ++k)
    {
      const fs::path outputs = scratch / "outputs";
      fs::create_directories(outputs);
      std::vector<std::string> command{ module.string(),
                                        "--inputSequence", inputs[k].string(),
                                        "--outputSequence", (outputs / "compensated.igs.mha").string(),
                                        "--outputTable", (outputs / "table.csv").string(),
                                        "--outputReport", (outputs / "report").string(),
                                        "--registrationMethod", a.GetString("registrationMethod"),
                                        "--threads", std::to_string(a.GetInt("threads")) };
      if (a.GetBool("writeFields"))
      {
        command.insert(command.end(), { "--outputDisplacementFieldSequence", (outputs / "fields.mha").string() });
      }
      if (a.GetBool("skipResidual"))
      {
        command.push_back("--skipResidual");
      }
      Run run = RunModuleProcess(command, folder / ("run-" + std::to_string(counts[k]) + ".log"));
      fs::remove_all(outputs);
      fs::remove(inputs[k]);
      run.frames = counts[k];
      std::cout << run.frames << " frames: " << run.seconds << " s, peak " << run.peakMB << " MB" << std::endl;
      runs.push_back(run);
    }

    WriteCSV(runs, frameMB, folder / "sequence-memory.csv");
    WritePlot(runs, frameMB, folder / "sequence-memory.png");
    const Run & longest = runs.back();
    double ratio = 0.0;
    for (const Run & run : runs)
    {
      ratio = 4 * run.frames == longest.frames ? longest.peakMB / run.peakMB : ratio;
    }
    a.SetReturnValue("largestPeak", longest.peakMB);
    a.SetReturnValue("peakRatio", ratio);
    std::cout << "peak " << longest.peakMB << " MB at " << longest.frames << " frames";
    if (ratio > 0.0)
    {
      std::cout << ", " << ratio << " x the peak at " << longest.frames / 4 << " frames";
    }
    std::cout << std::endl;
    return 0;
  });
}
