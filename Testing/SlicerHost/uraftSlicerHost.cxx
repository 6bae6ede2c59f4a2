#include "uraftSlicerHost.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <locale>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char ** environ;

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

std::string ReadText(const fs::path & path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw std::runtime_error("cannot read " + path.string());
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool IsExecutableFile(const fs::path & path)
{
  struct stat info
  {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

/** A number in the C locale, or nullopt. */
std::optional<double> Number(const std::string & text)
{
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double value = 0.0;
  in >> value;
  if (in.fail() || !(in >> std::ws).eof())
  {
    return std::nullopt;
  }
  return value;
}

std::string Trimmed(const std::string & text)
{
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return {};
  }
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

/** Reads what is available on `descriptor` into `text`; false at end of file. */
bool Drain(int descriptor, std::string & text)
{
  char buffer[65536];
  while (true)
  {
    const ssize_t count = ::read(descriptor, buffer, sizeof(buffer));
    if (count > 0)
    {
      text.append(buffer, static_cast<size_t>(count));
      return true;
    }
    if (count == 0)
    {
      return false;
    }
    if (errno == EINTR)
    {
      continue;
    }
    return errno == EAGAIN || errno == EWOULDBLOCK;
  }
}

} // namespace

std::vector<DiscoveredModule> DiscoverModules(const fs::path & folder)
{
  std::vector<DiscoveredModule> modules;
  std::error_code error;
  if (!fs::is_directory(folder, error))
  {
    return modules;
  }
  for (const fs::directory_entry & entry : fs::directory_iterator(folder, error))
  {
    const fs::path & xmlFile = entry.path();
    if (xmlFile.extension() != ".xml" || !entry.is_regular_file(error))
    {
      continue;
    }
    const fs::path executable = folder / xmlFile.stem();
    if (!IsExecutableFile(executable))
    {
      continue;
    }
    DiscoveredModule module;
    module.name = xmlFile.stem().string();
    module.executable = executable;
    module.xmlFile = xmlFile;
    module.xml = ReadText(xmlFile);
    try
    {
      module.description = cli::ModuleDescription::Parse(module.xml);
    }
    catch (const std::exception & e)
    {
      module.parseError = e.what();
    }
    modules.push_back(std::move(module));
  }
  std::sort(modules.begin(), modules.end(),
            [](const DiscoveredModule & a, const DiscoveredModule & b) { return a.name < b.name; });
  return modules;
}

std::string ProcessResult::Describe() const
{
  std::ostringstream text;
  if (timedOut)
  {
    text << "timed out after " << seconds << " s";
  }
  else if (signaled)
  {
    text << "signal " << signal << " (" << ::strsignal(signal) << ")";
  }
  else if (exited)
  {
    text << "exit " << exitCode;
  }
  else
  {
    text << "unknown end";
  }
  return text.str();
}

ProcessResult RunProcess(const fs::path & executable, const std::vector<std::string> & args, double timeoutSeconds,
                         const fs::path & workingDirectory)
{
  int outPipe[2];
  int errPipe[2];
  if (::pipe2(outPipe, O_CLOEXEC) != 0)
  {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  if (::pipe2(errPipe, O_CLOEXEC) != 0)
  {
    ::close(outPipe[0]);
    ::close(outPipe[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, outPipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, errPipe[1], STDERR_FILENO);
  if (!workingDirectory.empty())
  {
    posix_spawn_file_actions_addchdir_np(&actions, workingDirectory.c_str());
  }
  std::vector<std::string> argvText;
  argvText.push_back(executable.string());
  argvText.insert(argvText.end(), args.begin(), args.end());
  std::vector<char *> argv;
  for (std::string & arg : argvText)
  {
    argv.push_back(arg.data());
  }
  argv.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, argvText.front().c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(outPipe[1]);
  ::close(errPipe[1]);
  if (spawned != 0)
  {
    ::close(outPipe[0]);
    ::close(errPipe[0]);
    throw std::runtime_error("cannot start " + executable.string() + ": " + std::strerror(spawned));
  }
  ::fcntl(outPipe[0], F_SETFL, O_NONBLOCK);
  ::fcntl(errPipe[0], F_SETFL, O_NONBLOCK);

  ProcessResult result;
  bool outOpen = true;
  bool errOpen = true;
  while (outOpen || errOpen)
  {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > timeoutSeconds && !result.timedOut)
    {
      result.timedOut = true;
      ::kill(pid, SIGKILL);
    }
    pollfd descriptors[2];
    nfds_t count = 0;
    if (outOpen)
    {
      descriptors[count++] = { outPipe[0], POLLIN, 0 };
    }
    if (errOpen)
    {
      descriptors[count++] = { errPipe[0], POLLIN, 0 };
    }
    const int ready = ::poll(descriptors, count, 200);
    if (ready < 0 && errno != EINTR)
    {
      break;
    }
    for (nfds_t i = 0; i < count; ++i)
    {
      if (descriptors[i].revents == 0)
      {
        continue;
      }
      if (descriptors[i].fd == outPipe[0])
      {
        outOpen = Drain(outPipe[0], result.out);
      }
      else
      {
        errOpen = Drain(errPipe[0], result.err);
      }
    }
  }
  ::close(outPipe[0]);
  ::close(errPipe[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
  {
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status))
  {
    result.exited = true;
    result.exitCode = WEXITSTATUS(status);
  }
  else if (WIFSIGNALED(status))
  {
    result.signaled = true;
    result.signal = WTERMSIG(status);
  }
  return result;
}

ProgressLog ParseProgress(const std::string & out)
{
  static const std::regex start(
    R"(<filter-start><filter-name>([^<]*)</filter-name>(<filter-comment>[^<]*</filter-comment>)?</filter-start>)");
  static const std::regex progress(R"(<filter-progress>([^<]*)</filter-progress>)");
  static const std::regex stage(R"(<filter-stage-progress>([^<]*)</filter-stage-progress>)");
  static const std::regex end(
    R"(<filter-end><filter-name>([^<]*)</filter-name>(<filter-time>([^<]*)</filter-time>)?</filter-end>)");

  ProgressLog log;
  std::vector<std::string> open;
  std::istringstream lines(out);
  int number = 0;
  for (std::string line; std::getline(lines, line);)
  {
    ++number;
    line = Trimmed(line);
    if (line.rfind("<filter-", 0) != 0)
    {
      continue;
    }
    const std::string where = "line " + std::to_string(number) + " '" + line + "': ";
    std::smatch match;
    const auto value = [&](const std::string & text, std::vector<double> & values) {
      const std::optional<double> number = Number(text);
      if (!number || !std::isfinite(*number))
      {
        log.problems.push_back(where + "not a number");
        return;
      }
      if (*number < 0.0 || *number > 1.0)
      {
        log.problems.push_back(where + "outside [0, 1]");
      }
      values.push_back(*number);
    };
    if (std::regex_match(line, match, start))
    {
      ++log.starts;
      log.names.push_back(match[1]);
      open.push_back(match[1]);
    }
    else if (std::regex_match(line, match, progress))
    {
      if (open.empty())
      {
        log.problems.push_back(where + "progress outside <filter-start> ... <filter-end>");
      }
      const size_t before = log.progress.size();
      value(match[1], log.progress);
      if (log.progress.size() > before && before > 0 && log.progress.back() < log.progress[before - 1])
      {
        log.problems.push_back(where + "progress goes back from " + std::to_string(log.progress[before - 1]));
      }
    }
    else if (std::regex_match(line, match, stage))
    {
      if (open.empty())
      {
        log.problems.push_back(where + "stage progress outside <filter-start> ... <filter-end>");
      }
      value(match[1], log.stages);
    }
    else if (std::regex_match(line, match, end))
    {
      ++log.ends;
      if (open.empty())
      {
        log.problems.push_back(where + "<filter-end> without <filter-start>");
      }
      else
      {
        if (open.back() != match[1])
        {
          log.problems.push_back(where + "ends filter '" + std::string(match[1]) + "' but '" + open.back() +
                                 "' is running");
        }
        open.pop_back();
      }
      if (match[3].matched)
      {
        const std::optional<double> seconds = Number(match[3]);
        if (!seconds || !(*seconds >= 0.0))
        {
          log.problems.push_back(where + "filter-time is not a non-negative number");
        }
      }
    }
    else
    {
      log.problems.push_back(where + "not a well-formed progress element");
    }
  }
  for (const std::string & name : open)
  {
    log.problems.push_back("filter '" + name + "' never ends");
  }
  return log;
}

std::map<std::string, std::string> ReadReturnParameters(const fs::path & file)
{
  std::error_code error;
  if (!fs::is_regular_file(file, error))
  {
    throw std::runtime_error("no return-parameter file " + file.string());
  }
  std::map<std::string, std::string> values;
  std::istringstream lines(ReadText(file));
  for (std::string line; std::getline(lines, line);)
  {
    if (Trimmed(line).empty())
    {
      continue;
    }
    const auto equals = line.find('=');
    if (equals == std::string::npos)
    {
      throw std::runtime_error(file.string() + ": not a 'name = value' line: " + line);
    }
    const std::string name = Trimmed(line.substr(0, equals));
    if (name.empty() || values.count(name))
    {
      throw std::runtime_error(file.string() + ": empty or repeated name in: " + line);
    }
    values[name] = Trimmed(line.substr(equals + 1));
  }
  return values;
}

std::vector<std::string> CheckSlicerElements(const cli::ModuleDescription & d)
{
  std::vector<std::string> problems;
  const std::pair<const char *, const std::string *> elements[] = {
    { "category", &d.category },       { "title", &d.title },
    { "description", &d.description }, { "version", &d.version },
    { "documentation-url", &d.documentationUrl }, { "license", &d.license },
    { "contributor", &d.contributor }, { "acknowledgements", &d.acknowledgements }
  };
  for (const auto & [name, value] : elements)
  {
    if (Trimmed(*value).empty())
    {
      problems.push_back(std::string("no <") + name + ">");
    }
  }
  if (d.groups.empty())
  {
    problems.push_back("no <parameters> group");
  }
  for (const cli::ParameterGroup & group : d.groups)
  {
    if (Trimmed(group.label).empty())
    {
      problems.push_back("a <parameters> group without <label>");
    }
    for (const cli::ParameterDescription & p : group.parameters)
    {
      const std::string who = "<" + p.tag + "> " + (p.name.empty() ? "(unnamed)" : p.name) + ": ";
      if (Trimmed(p.name).empty())
      {
        problems.push_back(who + "no <name>");
      }
      if (Trimmed(p.label).empty())
      {
        problems.push_back(who + "no <label>");
      }
      if (Trimmed(p.description).empty())
      {
        problems.push_back(who + "no <description>");
      }
      if (p.longflag.empty() && p.flag.empty() && p.index < 0 && !p.IsReturnParameter())
      {
        problems.push_back(who + "neither flag nor index, and not a return parameter");
      }
      if (p.IsReturnParameter() && p.defaultValue)
      {
        problems.push_back(who + "a return parameter with a <default>");
      }
    }
  }
  return problems;
}

std::vector<std::string> FlagsMissingFromHelp(const cli::ModuleDescription & description, const std::string & help)
{
  // Flags are whole words of the help text: "--size" must not be found inside "--sizeX".
  const auto mentions = [&help](const std::string & word) {
    for (size_t at = help.find(word); at != std::string::npos; at = help.find(word, at + 1))
    {
      const bool before = at == 0 || std::isspace(static_cast<unsigned char>(help[at - 1])) || help[at - 1] == ',' ||
                          help[at - 1] == '[' || help[at - 1] == '(';
      const size_t after = at + word.size();
      const bool afterOk = after == help.size() || !(std::isalnum(static_cast<unsigned char>(help[after])) ||
                                                     help[after] == '_' || help[after] == '-');
      if (before && afterOk)
      {
        return true;
      }
    }
    return false;
  };
  std::vector<std::string> missing;
  for (const cli::ParameterDescription * p : description.Parameters())
  {
    if (!p->longflag.empty() && !mentions("--" + p->longflag))
    {
      missing.push_back("--" + p->longflag);
    }
    if (!p->flag.empty() && !mentions("-" + p->flag))
    {
      missing.push_back("-" + p->flag);
    }
    if ((p->index >= 0 || p->IsReturnParameter()) && help.find(p->name) == std::string::npos)
    {
      missing.push_back(p->name);
    }
  }
  for (const char * standard : { "--help", "--xml", "--returnparameterfile" })
  {
    if (!mentions(standard))
    {
      missing.push_back(standard);
    }
  }
  return missing;
}

bool IsSequence(const cli::ParameterDescription & p)
{
  return Contains(p.name, "sequence") || Contains(p.label, "sequence");
}

bool IsDisplacementField(const cli::ParameterDescription & p)
{
  if (IsSequence(p))
  {
    return false;
  }
  if (p.tag == "transform")
  {
    return p.type == "nonlinear" || Contains(p.name, "field");
  }
  const bool named = Contains(p.name, "displacement") || Contains(p.name, "deformation") ||
                     Contains(p.name, "field") || Contains(p.label, "displacement field");
  return (p.tag == "image" || p.tag == "file") && named;
}

std::vector<std::string> CheckDisplacementFieldDeclarations(const cli::ModuleDescription & description)
{
  std::vector<std::string> problems;
  for (const cli::ParameterDescription * p : description.Parameters())
  {
    if (p->channel != "output" || !IsDisplacementField(*p))
    {
      continue;
    }
    if (p->tag != "transform" || p->type != "nonlinear")
    {
      problems.push_back(p->name + ": a displacement field must be <transform type=\"nonlinear\">, not <" + p->tag +
                         (p->type.empty() ? "" : " type=\"" + p->type + "\"") + ">");
      continue;
    }
    if (p->reference.empty())
    {
      problems.push_back(p->name + ": no reference=\"...\" naming the image whose grid it lies on");
      continue;
    }
    const cli::ParameterDescription * reference = description.Find(p->reference);
    if (!reference || reference->tag != "image" || reference->channel != "input")
    {
      problems.push_back(p->name + ": reference=\"" + p->reference + "\" is not an input image of the module");
    }
  }
  return problems;
}

std::string CommandLine::Get(const std::string & name) const
{
  const auto found = m_Values.find(name);
  return found == m_Values.end() || found->second.empty() ? std::string() : found->second.front();
}

std::vector<std::string> CommandLine::Arguments() const
{
  std::vector<std::string> args;
  std::vector<std::pair<int, std::string>> positional;
  for (const cli::ParameterDescription * p : m_Description->Parameters())
  {
    const auto found = m_Values.find(p->name);
    if (found == m_Values.end())
    {
      continue;
    }
    if (p->index >= 0)
    {
      for (const std::string & value : found->second)
      {
        positional.emplace_back(p->index, value);
      }
      continue;
    }
    const std::string flag = !p->longflag.empty() ? "--" + p->longflag : "-" + p->flag;
    for (const std::string & value : found->second)
    {
      if (p->tag == "boolean" && (value == "true" || value == "false"))
      {
        if (value == "true")
        {
          args.push_back(flag);
        }
        continue;
      }
      args.push_back(flag);
      args.push_back(value);
    }
  }
  std::stable_sort(positional.begin(), positional.end(),
                   [](const auto & a, const auto & b) { return a.first < b.first; });
  for (const auto & item : positional)
  {
    args.push_back(item.second);
  }
  args.insert(args.end(), m_Extra.begin(), m_Extra.end());
  return args;
}

std::string CommandLine::Text() const
{
  std::string text;
  for (const std::string & arg : Arguments())
  {
    const bool quote = arg.empty() || arg.find_first_of(" \t'\"") != std::string::npos;
    text += (text.empty() ? "" : " ") + (quote ? "'" + arg + "'" : arg);
  }
  return text;
}

std::optional<std::string> DefaultValue(const cli::ParameterDescription & p)
{
  if (!p.defaultValue)
  {
    return std::nullopt;
  }
  if (p.tag == "boolean")
  {
    const std::string value = Lower(Trimmed(*p.defaultValue));
    return value == "true" || value == "1" || value == "yes" ? "true" : "false";
  }
  return Trimmed(*p.defaultValue);
}

std::string PreferredExtension(const cli::ParameterDescription & p)
{
  std::string extensions = p.fileExtensions;
  const auto comma = extensions.find(',');
  std::string first = Trimmed(extensions.substr(0, comma));
  if (!first.empty())
  {
    return first.front() == '.' ? first : "." + first;
  }
  if (p.tag == "image")
  {
    return ".mha";
  }
  if (p.tag == "transform")
  {
    return ".h5";
  }
  if (p.tag == "table")
  {
    return ".csv";
  }
  return {};
}

std::vector<std::string> ListTree(const fs::path & folder)
{
  std::vector<std::string> entries;
  std::error_code error;
  if (!fs::exists(folder, error))
  {
    return entries;
  }
  for (auto it = fs::recursive_directory_iterator(folder, error); !error && it != fs::recursive_directory_iterator();
       it.increment(error))
  {
    entries.push_back(fs::relative(it->path(), folder, error).string());
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

} // namespace uraft::host
