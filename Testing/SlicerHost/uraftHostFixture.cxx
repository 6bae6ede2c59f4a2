#include "uraftHostFixture.h"

#include "uraftImageIO.h"
#include "uraftSequenceIO.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

namespace uraft::host
{
namespace
{

std::string Lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

bool Contains(const std::string & text, const std::string & part)
{
  return Lower(text).find(Lower(part)) != std::string::npos;
}

std::string Quoted(const std::string & text)
{
  return "'" + text + "'";
}

/** Small settings of the project's modules, so that a run takes seconds. */
const std::map<std::string, std::map<std::string, std::string>> & ModuleSettings()
{
  static const std::map<std::string, std::map<std::string, std::string>> settings{
    { "SimulateRespiratoryUltrasound", { { "numberOfFrames", "12" }, { "size", "64,48" } } },
    { "URAFTRegistration", { { "registrationMethod", "demons" }, { "iterations", "5" } } },
    { "URAFTTrain",
      { { "steps", "2" },
        { "cropSize", "64" },
        { "batchSize", "1" },
        { "validationPairs", "1" },
        { "iterations", "1" },
        { "modelIterations", "1" },
        { "validationInterval", "1" },
        { "checkpointInterval", "1" },
        // The module trains or exports; a data set of its own would replace the sequence it is given.
        { "exportDataset", "" },
        { "dataset", "" } } },
    { "URAFTTrainConfidence",
      { { "pairs", "2" }, { "validationPairs", "1" }, { "cropSize", "64" }, { "steps", "2" }, { "batchSize", "1" } } },
    { "URAFTTrainFineUpdate",
      { { "pairs", "2" },
        { "validationPairs", "1" },
        { "pairSize", "40" },
        { "cropSize", "32" },
        { "fineIterations", "1" },
        { "steps", "2" },
        { "batchSize", "1" } } },
    // An empty value leaves the parameter out: the adapted network's file needs the network.
    { "RespiratoryMotionCompensation", { { "registrationMethod", "demons" }, { "iterations", "5" }, { "outputModel", "" } } },
    // One short simulated dataset: the defaults are a full benchmark run (minutes in a release build, more than
    // a test may take under the sanitizers).
    { "URAFTBenchmark",
      { { "methods", "uraftSmall,demons,dis" },
        { "datasets", "lung" },
        { "frames", "6" },
        { "size", "64" },
        { "memoryCurveSizes", "64,128" } } },
    // Two tiny sequences: the defaults are thousands of full-size frames.
    { "URAFTStreamingBenchmark", { { "frameCounts", "4,16" }, { "frameSize", "64,48" }, { "frameRate", "8" } } },
  };
  return settings;
}

/** Settings for any module: one thread (the host shares the machine), a demons method where there is a choice
 *  (no trained model needed). */
std::optional<std::string> GenericSetting(const cli::ParameterDescription & p)
{
  if ((p.tag == "integer" || p.tag == "integer-enumeration") && Lower(p.name) == "threads")
  {
    return "1";
  }
  if (p.tag == "string-enumeration" && Contains(p.name, "method"))
  {
    for (const char * preferred : { "demons", "diffeomorphicDemons", "symmetricDemons" })
    {
      if (std::find(p.elements.begin(), p.elements.end(), preferred) != p.elements.end())
      {
        return std::string(preferred);
      }
    }
  }
  return std::nullopt;
}

unsigned NextCounter()
{
  static std::atomic<unsigned> counter{ 0 };
  return counter++;
}

std::string FirstLine(const std::string & text)
{
  return text.substr(0, text.find('\n'));
}

/** Markers of a crash report or an uncaught exception in a module's stderr. */
std::optional<std::string> CrashMarker(const std::string & err)
{
  for (const char * marker : { "terminate called", "stack trace", "backtrace", "exception raised from", "frame #",
                               "core dumped", "segmentation fault", "aborted", "addresssanitizer",
                               "runtime error:", "what():" })
  {
    if (Contains(err, marker))
    {
      return std::string(marker);
    }
  }
  return std::nullopt;
}

template <typename TImage>
bool AllFinite(const TImage * image)
{
  const auto count = image->GetBufferedRegion().GetNumberOfPixels();
  const auto * buffer = image->GetBufferPointer();
  for (size_t i = 0; i < count; ++i)
  {
    if constexpr (std::is_same_v<typename TImage::PixelType, float>)
    {
      if (!std::isfinite(buffer[i]))
      {
        return false;
      }
    }
    else
    {
      for (unsigned c = 0; c < TImage::PixelType::Dimension; ++c)
      {
        if (!std::isfinite(buffer[i][c]))
        {
          return false;
        }
      }
    }
  }
  return true;
}

/** Reads an output of the given kind; a message when it cannot be read or holds non-finite values. */
std::optional<std::string> CheckOutputFile(const cli::ModuleDescription & d, const cli::ParameterDescription & p,
                                           const CommandLine & commandLine, const fs::path & path)
{
  std::error_code error;
  const DataKind kind = KindOf(p);
  if (kind == DataKind::Folder)
  {
    return fs::is_directory(path, error) ? std::nullopt : std::optional<std::string>("no folder " + path.string());
  }
  if (!fs::is_regular_file(path, error))
  {
    return "output " + p.name + " was not written: " + path.string();
  }
  if (fs::file_size(path, error) == 0)
  {
    return "output " + p.name + " is empty: " + path.string();
  }
  try
  {
    switch (kind)
    {
      case DataKind::Frame:
      case DataKind::MovingFrame:
        if (!AllFinite(ReadImage(path).GetPointer()))
        {
          return "output " + p.name + " holds non-finite pixels";
        }
        break;
      case DataKind::Sequence:
        for (const auto & frame : ReadSequence(path).frames)
        {
          if (!AllFinite(frame.GetPointer()))
          {
            return "output " + p.name + " holds non-finite pixels";
          }
        }
        break;
      case DataKind::Field:
      {
        const DisplacementFieldType::Pointer field = ReadDisplacementField(path);
        if (!AllFinite(field.GetPointer()))
        {
          return "output " + p.name + " holds non-finite displacements";
        }
        if (!p.reference.empty() && commandLine.Has(p.reference))
        {
          const ImageType::Pointer reference = ReadImage(commandLine.Get(p.reference));
          if (!SameGrid(field, reference))
          {
            return "output " + p.name + " does not lie on the grid of its reference " + p.reference;
          }
        }
        break;
      }
      case DataKind::FieldSequence:
        for (const auto & field : ReadDisplacementFieldSequence(path).fields)
        {
          if (!AllFinite(field.GetPointer()))
          {
            return "output " + p.name + " holds non-finite displacements";
          }
        }
        break;
      default:
        break;
    }
  }
  catch (const std::exception & e)
  {
    return "output " + p.name + " cannot be read back: " + e.what();
  }
  (void)d;
  return std::nullopt;
}

} // namespace

fs::path ModuleFolder()
{
  if (const char * folder = std::getenv("URAFT_MODULE_FOLDER"); folder && *folder)
  {
    return folder;
  }
  return fs::path(URAFT_BINARY_DIR) / "bin";
}

const std::vector<DiscoveredModule> & Modules()
{
  static const std::vector<DiscoveredModule> modules = DiscoverModules(ModuleFolder());
  return modules;
}

const DiscoveredModule * FindModule(const std::string & name)
{
  for (const DiscoveredModule & module : Modules())
  {
    if (module.name == name)
    {
      return &module;
    }
  }
  return nullptr;
}

std::vector<std::string> ModuleNames()
{
  std::vector<std::string> names;
  for (const DiscoveredModule & module : Modules())
  {
    names.push_back(module.name);
  }
  return names;
}

HostData & HostData::Get()
{
  static HostData data;
  return data;
}

HostData::HostData()
{
  // Keyed by the simulator build, so that a rebuilt simulator makes new data; shared by the test processes.
  const DiscoveredModule * simulator = FindModule("SimulateRespiratoryUltrasound");
  if (!simulator)
  {
    throw std::runtime_error("SimulateRespiratoryUltrasound is not in " + ModuleFolder().string());
  }
  struct stat info
  {};
  ::stat(simulator->executable.c_str(), &info);
  const std::string key = std::to_string(static_cast<long long>(info.st_mtime)) + "-" +
                          std::to_string(static_cast<long long>(info.st_size));
  m_Folder = fs::path(URAFT_BINARY_DIR) / "Testing" / "Temporary" / "SlicerHostData" / key;
  fs::create_directories(m_Folder);
}

fs::path HostData::Derived(const std::string & name, const std::function<void(const fs::path &)> & make)
{
  const fs::path target = m_Folder / name;
  std::error_code error;
  if (fs::exists(target, error))
  {
    return target;
  }
  // Made in a private folder under the final name (writers choose the format by extension), then renamed:
  // processes running at the same time never see a partial file.
  const fs::path scratch =
    m_Folder / (".make-" + std::to_string(::getpid()) + "-" + std::to_string(NextCounter()));
  fs::create_directories(scratch);
  try
  {
    make(scratch / name);
    fs::rename(scratch / name, target);
  }
  catch (...)
  {
    fs::remove_all(scratch, error);
    throw;
  }
  fs::remove_all(scratch, error);
  return target;
}

fs::path HostData::Sequence(const std::string & extension)
{
  const fs::path base = Derived("sequence.igs.mha", [this](const fs::path & path) {
    const DiscoveredModule * simulator = FindModule("SimulateRespiratoryUltrasound");
    const fs::path fields = path.parent_path() / "fields.mha";
    const ProcessResult result = RunProcess(simulator->executable,
                                            { "--outputSequence", path.string(), "--outputDisplacementFieldSequence",
                                              fields.string(), "--numberOfFrames", "16", "--size", "80,72",
                                              "--frameRate", "8", "--seed", "3", "--tissue", "lung" },
                                            600.0);
    if (!result.exited || result.exitCode != 0)
    {
      throw std::runtime_error("SimulateRespiratoryUltrasound failed (" + result.Describe() + "): " + result.err);
    }
    fs::rename(fields, m_Folder / "fields.mha");
  });
  if (extension == ".igs.mha")
  {
    return base;
  }
  return Derived("sequence" + extension,
                 [&base](const fs::path & path) { WriteSequence(ReadSequence(base), path, true); });
}

fs::path HostData::FieldSequence(const std::string & extension)
{
  Sequence();
  const fs::path base = m_Folder / "fields.mha";
  if (extension == ".mha")
  {
    return base;
  }
  return Derived("fields" + extension, [&base](const fs::path & path) {
    WriteDisplacementFieldSequence(ReadDisplacementFieldSequence(base), path);
  });
}

fs::path HostData::Frame(bool moving, const std::string & extension)
{
  const fs::path sequence = Sequence();
  const int index = moving ? 3 : 0;
  return Derived("frame" + std::to_string(index) + extension, [&](const fs::path & path) {
    uraft::WriteImage(ReadSequence(sequence).frames.at(index), path);
  });
}

fs::path HostData::Field(const std::string & extension)
{
  const fs::path fields = FieldSequence();
  return Derived("field3" + extension, [&](const fs::path & path) {
    WriteDisplacementField(ReadDisplacementFieldSequence(fields).fields.at(3), path);
  });
}

fs::path HostData::Model()
{
  const DiscoveredModule * train = FindModule("URAFTTrain");
  if (!train)
  {
    return {};
  }
  return Derived("model.pt", [train](const fs::path & path) {
    const ProcessResult result = RunProcess(
      train->executable,
      { "--outputModel", path.string(), "--steps", "2", "--cropSize", "64", "--batchSize", "1", "--validationPairs",
        "1", "--iterations", "1", "--modelIterations", "1", "--threads", "1" },
      900.0);
    if (!result.exited || result.exitCode != 0)
    {
      throw std::runtime_error("URAFTTrain failed (" + result.Describe() + "): " + result.err);
    }
  });
}

RunFolder::RunFolder()
{
  const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  // Several folders in one test get their own names, so that a failed one is kept for inspection.
  static std::string lastTest;
  static int count = 0;
  count = name == lastTest ? count + 1 : 0;
  lastTest = name;
  if (count > 0)
  {
    name += "-" + std::to_string(count);
  }
  m_Root = fs::path(URAFT_BINARY_DIR) / "Testing" / "Temporary" / "SlicerHost" / name;
  fs::remove_all(m_Root);
  m_In = m_Root / "in";
  m_Out = m_Root / "out";
  fs::create_directories(m_In);
  fs::create_directories(m_Out);
}

RunFolder::~RunFolder()
{
  const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info && !info->result()->Failed())
  {
    std::error_code ignored;
    fs::remove_all(m_Root, ignored);
  }
}

DataKind KindOf(const cli::ParameterDescription & p)
{
  if (p.tag == "directory")
  {
    return DataKind::Folder;
  }
  if (p.tag != "image" && p.tag != "transform" && p.tag != "file" && p.tag != "table")
  {
    return DataKind::None;
  }
  if (Contains(p.fileExtensions, ".pt") || Contains(p.name, "model"))
  {
    return DataKind::Model;
  }
  const bool fieldLike = p.type == "vector" || Contains(p.name, "displacement") || Contains(p.name, "field");
  const bool imageFile = p.tag == "image" || Contains(p.fileExtensions, ".mha") || Contains(p.fileExtensions, ".nrrd") ||
                         Contains(p.fileExtensions, ".mp4");
  if (IsSequence(p) || (p.multiple && imageFile))
  {
    return fieldLike ? DataKind::FieldSequence : DataKind::Sequence;
  }
  if (IsDisplacementField(p) || p.tag == "transform")
  {
    return DataKind::Field;
  }
  if (p.tag == "image")
  {
    return Contains(p.name, "moving") ? DataKind::MovingFrame : DataKind::Frame;
  }
  return DataKind::Other;
}

namespace
{

/** A loopback port nothing listens on now. */
int FreeLoopbackPort()
{
  const int descriptor = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  ::bind(descriptor, reinterpret_cast<sockaddr *>(&address), length);
  ::getsockname(descriptor, reinterpret_cast<sockaddr *>(&address), &length);
  ::close(descriptor);
  return ntohs(address.sin_port);
}

/** Another module running beside the hosted one. */
class ProcessCompanion : public Companion
{
public:
  ProcessCompanion(const fs::path & executable, std::vector<std::string> arguments)
    : m_Run(std::async(std::launch::async, [executable, arguments] { return RunProcess(executable, arguments, 120); }))
  {}
  ~ProcessCompanion() override { m_Run.wait(); }

private:
  std::future<ProcessResult> m_Run;
};

/** A client that connects (retrying while the server starts) and reads until the server closes. */
class ReadingCompanion : public Companion
{
public:
  explicit ReadingCompanion(int port)
    : m_Thread([port] {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (std::chrono::steady_clock::now() < deadline)
      {
        const int descriptor = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        address.sin_port = htons(static_cast<uint16_t>(port));
        if (::connect(descriptor, reinterpret_cast<sockaddr *>(&address), sizeof(address)) == 0)
        {
          char buffer[65536];
          while (::recv(descriptor, buffer, sizeof(buffer), 0) > 0)
          {
          }
          ::close(descriptor);
          return;
        }
        ::close(descriptor);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    })
  {}
  ~ReadingCompanion() override { m_Thread.join(); }

private:
  std::thread m_Thread;
};

} // namespace

std::unique_ptr<Companion> StartCompanion(const DiscoveredModule & module, CommandLine & commandLine)
{
  if (module.name == "URAFTReplayServer")
  {
    const int port = FreeLoopbackPort();
    commandLine.Set("port", std::to_string(port));
    commandLine.Set("frameRate", "50");
    return std::make_unique<ReadingCompanion>(port);
  }
  if (module.name == "LiveRespiratoryMotionCompensation")
  {
    const DiscoveredModule * replay = FindModule("URAFTReplayServer");
    if (!replay)
    {
      return nullptr;
    }
    const int port = FreeLoopbackPort();
    commandLine.Set("inputServer", "127.0.0.1:" + std::to_string(port));
    commandLine.Set("reconnect", "true");
    commandLine.Set("maximumFrames", "3");
    commandLine.Set("outputPort", std::to_string(FreeLoopbackPort()));
    return std::make_unique<ProcessCompanion>(
      replay->executable, std::vector<std::string>{ "--inputSequence", HostData::Get().Sequence().string(), "--port",
                                                    std::to_string(port), "--frameRate", "20", "--waitSeconds", "60" });
  }
  return nullptr;
}

CommandLine ValidCommandLine(const DiscoveredModule & module, RunFolder & folder)
{
  CommandLine commandLine(module.description);
  HostData & data = HostData::Get();
  const auto settings = ModuleSettings().find(module.name);
  for (const cli::ParameterDescription * p : module.description.Parameters())
  {
    if (p->IsReturnParameter())
    {
      continue;
    }
    if (settings != ModuleSettings().end())
    {
      const auto setting = settings->second.find(p->name);
      if (setting != settings->second.end())
      {
        if (!setting->second.empty())
        {
          commandLine.Set(p->name, setting->second);
        }
        continue;
      }
    }
    if (const std::optional<std::string> setting = GenericSetting(*p))
    {
      commandLine.Set(p->name, *setting);
      continue;
    }
    const DataKind kind = KindOf(*p);
    std::string extension = PreferredExtension(*p);
    if (p->channel == "output" && kind != DataKind::None)
    {
      if (kind == DataKind::Folder)
      {
        fs::create_directories(folder.Out() / p->name);
        folder.AddHostMade(p->name);
        commandLine.Set(p->name, (folder.Out() / p->name).string());
      }
      else
      {
        commandLine.Set(p->name, (folder.Out() / (p->name + extension)).string());
      }
      continue;
    }
    if (p->channel == "input" || (kind != DataKind::None && p->channel.empty()))
    {
      switch (kind)
      {
        case DataKind::Folder:
          fs::create_directories(folder.In() / p->name);
          commandLine.Set(p->name, (folder.In() / p->name).string());
          continue;
        case DataKind::Sequence:
          commandLine.Set(p->name, data.Sequence(extension.empty() || extension == ".mha" ? ".igs.mha" : extension)
                                     .string());
          continue;
        case DataKind::FieldSequence:
          commandLine.Set(p->name, data.FieldSequence(extension.empty() ? ".mha" : extension).string());
          continue;
        case DataKind::Field:
          commandLine.Set(p->name, data.Field(extension.empty() ? ".mha" : extension).string());
          continue;
        case DataKind::Frame:
        case DataKind::MovingFrame:
          commandLine.Set(p->name, data.Frame(kind == DataKind::MovingFrame, extension.empty() ? ".mha" : extension)
                                     .string());
          continue;
        default:
          break; // no data of this kind (a model, a table): left out, as a user would
      }
    }
    if (kind == DataKind::None)
    {
      if (const std::optional<std::string> value = DefaultValue(*p))
      {
        commandLine.Set(p->name, *value);
      }
    }
  }
  return commandLine;
}

ProcessResult RunHosted(const DiscoveredModule & module, const CommandLine & commandLine, const RunFolder & folder,
                  double timeoutSeconds)
{
  std::vector<std::string> args = commandLine.Arguments();
  args.push_back("--returnparameterfile");
  args.push_back((folder.Out() / "return.txt").string());
  return RunProcess(module.executable, args, timeoutSeconds, folder.Out().parent_path());
}

::testing::AssertionResult FailsCleanly(const DiscoveredModule & module, const ProcessResult & result,
                                        const RunFolder & folder, int exitCode)
{
  const std::string context = "\n  stderr: " + Quoted(result.err) + "\n  stdout: " + Quoted(result.out.substr(0, 2000));
  if (result.timedOut || result.signaled || !result.exited)
  {
    return ::testing::AssertionFailure() << module.name << " did not exit: " << result.Describe() << context;
  }
  if (result.exitCode != exitCode)
  {
    return ::testing::AssertionFailure() << module.name << " ended with " << result.Describe() << ", expected exit "
                                         << exitCode << context;
  }
  const auto newlines = std::count(result.err.begin(), result.err.end(), '\n');
  const bool oneLine = !result.err.empty() && (newlines == 0 || (newlines == 1 && result.err.back() == '\n'));
  if (!oneLine)
  {
    return ::testing::AssertionFailure() << module.name << " printed " << newlines
                                         << " line(s) on stderr, expected exactly one" << context;
  }
  const std::string prefix = module.name + ": error: ";
  if (result.err.rfind(prefix, 0) != 0 || result.err.size() <= prefix.size() + 1)
  {
    return ::testing::AssertionFailure() << "the error line does not start with " << Quoted(prefix) << context;
  }
  if (const auto marker = CrashMarker(result.err))
  {
    return ::testing::AssertionFailure() << "the error line shows " << Quoted(*marker) << context;
  }
  std::vector<std::string> left;
  for (const std::string & entry : ListTree(folder.Out()))
  {
    if (!folder.HostMade().count(entry))
    {
      left.push_back(entry);
    }
  }
  if (!left.empty())
  {
    std::string names;
    for (const std::string & entry : left)
    {
      names += " " + entry;
    }
    return ::testing::AssertionFailure() << "a failed run left in out/:" << names << context;
  }
  return ::testing::AssertionSuccess() << FirstLine(result.err);
}

::testing::AssertionResult SucceedsAsAHostExpects(const DiscoveredModule & module, const CommandLine & commandLine,
                                                  const ProcessResult & result, const RunFolder & folder)
{
  const std::string context = "\n  command: " + module.name + " " + commandLine.Text() + "\n  stderr: " +
                              Quoted(result.err.substr(0, 4000));
  if (!result.exited || result.exitCode != 0)
  {
    return ::testing::AssertionFailure() << module.name << " ended with " << result.Describe() << context;
  }
  if (const auto marker = CrashMarker(result.err))
  {
    return ::testing::AssertionFailure() << "stderr shows " << Quoted(*marker) << context;
  }
  const ProgressLog progress = ParseProgress(result.out);
  if (!progress.problems.empty())
  {
    std::string problems;
    for (const std::string & problem : progress.problems)
    {
      problems += "\n    " + problem;
    }
    return ::testing::AssertionFailure() << "malformed progress:" << problems << context;
  }
  std::map<std::string, std::string> returned;
  try
  {
    returned = ReadReturnParameters(folder.Out() / "return.txt");
  }
  catch (const std::exception & e)
  {
    return ::testing::AssertionFailure() << e.what() << context;
  }
  for (const cli::ParameterDescription * p : module.description.Parameters())
  {
    if (!p->IsReturnParameter())
    {
      continue;
    }
    const auto value = returned.find(p->name);
    if (value == returned.end())
    {
      return ::testing::AssertionFailure() << "return parameter " << p->name << " is missing from the file"
                                           << context;
    }
    if (p->tag == "integer" || p->tag == "float" || p->tag == "double")
    {
      char * end = nullptr;
      const double number = std::strtod(value->second.c_str(), &end);
      if (end == value->second.c_str() || *end != '\0' || !std::isfinite(number))
      {
        return ::testing::AssertionFailure() << "return parameter " << p->name << " = " << Quoted(value->second)
                                             << " is not a finite number" << context;
      }
      if (p->tag == "integer" && number != std::round(number))
      {
        return ::testing::AssertionFailure() << "return parameter " << p->name << " = " << value->second
                                             << " is not an integer" << context;
      }
    }
  }
  for (const cli::ParameterDescription * p : module.description.Parameters())
  {
    if (p->IsOutputPath() && commandLine.Has(p->name))
    {
      if (const auto problem = CheckOutputFile(module.description, *p, commandLine, commandLine.Get(p->name)))
      {
        return ::testing::AssertionFailure() << *problem << context;
      }
    }
  }
  for (const std::string & entry : ListTree(folder.Out()))
  {
    if (fs::path(entry).filename().string().front() == '.')
    {
      return ::testing::AssertionFailure() << "hidden file left in out/: " << entry << context;
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult SucceedsOrFailsCleanly(const DiscoveredModule & module, const CommandLine & commandLine,
                                                  const ProcessResult & result, const RunFolder & folder)
{
  if (result.exited && result.exitCode == 0)
  {
    return SucceedsAsAHostExpects(module, commandLine, result, folder);
  }
  return FailsCleanly(module, result, folder, 1); // input the module cannot use
}

void WriteText(const fs::path & path, const std::string & text)
{
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out)
  {
    throw std::runtime_error("cannot write " + path.string());
  }
}

void Truncate(const fs::path & from, const fs::path & to, double fraction)
{
  std::ifstream in(from, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes.resize(static_cast<size_t>(static_cast<double>(bytes.size()) * fraction));
  WriteText(to, bytes);
}

} // namespace uraft::host
