#include "uraftCommandLine.h"

#include "uraftAtomicOutput.h"
#include "uraftText.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

namespace uraft::cli
{
namespace
{

// The options every module has, taken out of argv before the module's own parameters are parsed.
struct StandardOptions
{
  bool help = false;
  bool xml = false;
  bool version = false;
  bool echo = false;
  std::optional<std::string> returnParameterFile;
  std::vector<std::string> moduleArguments;
};

StandardOptions SplitStandardOptions(const std::vector<std::string> & args)
{
  StandardOptions options;
  for (size_t i = 0; i < args.size(); ++i)
  {
    const std::string & arg = args[i];
    const std::string name = arg.substr(0, arg.find('='));
    const bool hasInlineValue = name.size() < arg.size();
    const auto takeValue = [&]() -> std::string {
      if (hasInlineValue)
      {
        return arg.substr(name.size() + 1);
      }
      if (i + 1 >= args.size())
      {
        throw UsageError("missing value for " + name);
      }
      return args[++i];
    };
    if (arg == "--")
    {
      options.moduleArguments.insert(options.moduleArguments.end(), args.begin() + i, args.end());
      break;
    }
    if (arg == "--help" || arg == "-h")
    {
      options.help = true;
    }
    else if (arg == "--xml")
    {
      options.xml = true;
    }
    else if (arg == "--version")
    {
      options.version = true;
    }
    else if (arg == "--echo")
    {
      options.echo = true;
    }
    else if (name == "--returnparameterfile")
    {
      options.returnParameterFile = takeValue();
    }
    else if (name == "--processinformationaddress")
    {
      takeValue(); // Slicer's shared-memory progress channel; stdout progress is used instead
    }
    else
    {
      options.moduleArguments.push_back(arg);
    }
  }
  return options;
}

std::vector<std::string> PathsOf(const Arguments & arguments, const ParameterDescription & parameter)
{
  return parameter.multiple ? arguments.GetStringVector(parameter.name)
                            : std::vector{ arguments.GetString(parameter.name) };
}

// The description's fileExtensions (".mha,.nrrd") name the formats the module writes.
void CheckExtension(const ParameterDescription & parameter, const std::filesystem::path & path)
{
  if (parameter.fileExtensions.empty())
  {
    return;
  }
  const std::string name = ToLower(path.filename().string());
  for (const std::string & piece : Split(parameter.fileExtensions, ','))
  {
    const std::string extension = ToLower(piece);
    if (!extension.empty() && name.size() > extension.size() &&
        name.compare(name.size() - extension.size(), extension.size(), extension) == 0)
    {
      return;
    }
  }
  const std::string option = parameter.longflag.empty() ? parameter.name : "--" + parameter.longflag;
  throw UsageError(option + " " + path.string() + ": unsupported file type (use one of " + parameter.fileExtensions +
                   ")");
}

// Checks every output before any work, so a long run never fails at its very end for a bad path.
void CheckOutputs(const Arguments & arguments, const std::optional<std::string> & returnParameterFile)
{
  for (const ParameterDescription * parameter : arguments.Description().Parameters())
  {
    if (!parameter->IsOutputPath() || !arguments.HasValue(parameter->name))
    {
      continue;
    }
    for (const std::filesystem::path path : PathsOf(arguments, *parameter))
    {
      if (parameter->tag == "directory" && std::filesystem::is_directory(path))
      {
        CheckWritable(path / ".uraft-write-check");
      }
      else if (parameter->tag == "directory" && std::filesystem::exists(path))
      {
        throw std::runtime_error("cannot write " + path.string() + ": it is a file, not a folder");
      }
      else
      {
        CheckWritable(path);
        CheckExtension(*parameter, path);
      }
    }
  }
  if (returnParameterFile)
  {
    CheckWritable(*returnParameterFile);
  }
}

void Echo(const Arguments & arguments)
{
  for (const ParameterDescription * parameter : arguments.Description().Parameters())
  {
    if (!parameter->IsReturnParameter() && arguments.HasValue(parameter->name))
    {
      std::cout << parameter->name << "=" << arguments.GetString(parameter->name) << "\n";
    }
  }
  std::cout.flush();
}

void WriteReturnParameters(const Arguments & arguments, AtomicOutput & output)
{
  std::ofstream stream(output.TemporaryPath());
  for (const ParameterDescription * parameter : arguments.Description().Parameters())
  {
    const auto value = arguments.ReturnValues().find(parameter->name);
    if (value != arguments.ReturnValues().end())
    {
      stream << parameter->name << " = " << OneLine(value->second) << "\n";
    }
  }
  stream.close();
  if (!stream)
  {
    throw std::runtime_error("cannot write " + output.Target().string());
  }
}

// Points every output file at a temporary file of the group (folders are the module's to fill).
void RedirectOutputFiles(Arguments & arguments, AtomicOutputGroup & outputs)
{
  for (const ParameterDescription * parameter : arguments.Description().Parameters())
  {
    if (!parameter->IsOutputPath() || parameter->tag == "directory" || !arguments.HasValue(parameter->name))
    {
      continue;
    }
    std::string temporaries;
    for (const std::string & path : PathsOf(arguments, *parameter))
    {
      temporaries += (temporaries.empty() ? "" : ",") + outputs.Add(path).TemporaryPath().string();
    }
    arguments.Redirect(parameter->name, temporaries);
  }
}

int Fail(const std::string & executable, std::string_view message, int exitCode) noexcept
{
  try
  {
    std::cout.flush();
    const std::string line = OneLine(message);
    std::cerr << executable << ": error: " << (line.empty() ? "unknown error" : line) << std::endl;
  }
  catch (...)
  {
    // Nothing more can be reported; the exit code still tells the failure.
  }
  return exitCode;
}

int Run(std::string_view xml, const std::string & executable, const std::vector<std::string> & args,
        const std::function<int(Arguments &)> & body, OutputCommit commit)
{
  StandardOptions options = SplitStandardOptions(args);
  // The XML is printed before it is parsed: it is what a host reads to discover the module.
  if (options.xml)
  {
    std::cout << xml;
    std::cout.flush();
    return 0;
  }
  const ModuleDescription description = ModuleDescription::Parse(xml);
  if (options.help)
  {
    std::cout << description.Usage(executable);
    std::cout.flush();
    return 0;
  }
  if (options.version)
  {
    std::cout << executable << " version " << (description.version.empty() ? "unknown" : description.version) << "\n";
    std::cout.flush();
    return 0;
  }
  Arguments arguments = ParseArguments(description, options.moduleArguments);
  CheckOutputs(arguments, options.returnParameterFile);
  if (options.echo)
  {
    Echo(arguments);
  }
  AtomicOutputGroup outputs;
  if (commit == OutputCommit::AllAtTheEnd)
  {
    RedirectOutputFiles(arguments, outputs);
  }
  const int exitCode = body(arguments);
  std::cout.flush();
  if (exitCode == 0)
  {
    if (options.returnParameterFile)
    {
      WriteReturnParameters(arguments, outputs.Add(*options.returnParameterFile));
    }
    outputs.Commit();
  }
  return exitCode;
}

} // namespace

int RunModule(std::string_view xml, int argc, char * argv[], const std::function<int(Arguments &)> & body,
              OutputCommit commit)
{
  std::string executable = "module";
  try
  {
    if (argc > 0 && argv && argv[0] && *argv[0])
    {
      executable = std::filesystem::path(argv[0]).filename().string();
    }
    std::vector<std::string> args;
    for (int i = 1; i < argc && argv; ++i)
    {
      args.emplace_back(argv[i] ? argv[i] : "");
    }
    const int exitCode = Run(xml, executable, args, body, commit);
    std::cout.flush();
    return exitCode;
  }
  catch (const UsageError & error)
  {
    return Fail(executable, error.what(), 2);
  }
  catch (const std::exception & error)
  {
    return Fail(executable, error.what(), 1);
  }
  catch (...)
  {
    return Fail(executable, "unknown error", 1);
  }
}

} // namespace uraft::cli
