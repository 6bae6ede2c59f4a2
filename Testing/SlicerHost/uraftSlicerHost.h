#ifndef uraftSlicerHost_h
#define uraftSlicerHost_h

// A minimal Slicer-like host for command-line modules: it finds modules by their XML description alone, builds
// command lines from the description, runs the executables and checks what a host relies on (the progress
// protocol on stdout, the return-parameter file, one-line errors).

#include "uraftModuleDescription.h"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace uraft::host
{

namespace fs = std::filesystem;

/** A module found in a folder: an executable `<Name>` with `<Name>.xml` beside it. */
struct DiscoveredModule
{
  std::string name;
  fs::path executable;
  fs::path xmlFile;
  std::string xml;                        ///< the text of `<Name>.xml`
  cli::ModuleDescription description;     ///< parsed with the project's parser
  std::string parseError;                 ///< non-empty when the XML did not parse
};

/** Every `<Name>.xml` in `folder` next to an executable regular file `<Name>`, sorted by name. */
std::vector<DiscoveredModule> DiscoverModules(const fs::path & folder);

/** How a child process ended and what it printed. */
struct ProcessResult
{
  bool exited = false;     ///< ended through exit()/return from main
  int exitCode = -1;       ///< valid when `exited`
  bool signaled = false;   ///< killed by a signal (abort, segmentation fault, the timeout)
  int signal = 0;
  bool timedOut = false;   ///< killed by the host after the time limit
  double seconds = 0.0;
  std::string out;
  std::string err;

  /** "exit 2", "signal 6 (Aborted)", "timed out after 30 s". */
  std::string Describe() const;
};

/** Runs `executable args...` with stdin from /dev/null, collecting stdout and stderr; kills it (SIGKILL) after
 *  `timeoutSeconds`. Never throws for a failing child; throws std::runtime_error if it cannot be started. */
ProcessResult RunProcess(const fs::path & executable, const std::vector<std::string> & args, double timeoutSeconds,
                         const fs::path & workingDirectory = {});

/** The Slicer progress protocol found on a module's stdout. */
struct ProgressLog
{
  int starts = 0;                 ///< <filter-start> lines
  int ends = 0;                   ///< <filter-end> lines
  std::vector<std::string> names; ///< filter names of the start lines
  std::vector<double> progress;   ///< <filter-progress> values in order
  std::vector<double> stages;     ///< <filter-stage-progress> values in order
  std::vector<std::string> problems; ///< malformed lines, values outside [0, 1], decreasing progress, bad order

  bool Empty() const { return starts == 0 && ends == 0 && progress.empty() && stages.empty(); }
};

/** Parses every line of `out` that starts with `<filter-` and checks it against the protocol: known elements,
 *  well-formed, values in [0, 1], overall progress never decreasing, progress only between a start and its
 *  end, every start ended with the same filter name. Other lines are ignored. */
ProgressLog ParseProgress(const std::string & out);

/** `name = value` lines of a return-parameter file. Throws std::runtime_error for a missing file or a line
 *  that is not of that form. */
std::map<std::string, std::string> ReadReturnParameters(const fs::path & file);

/** Problems of a description against what Slicer shows: empty category, title, description, version,
 *  documentation-url, license, contributor or acknowledgements; parameters without name, label or description;
 *  parameters without flag or index that are not return parameters. */
std::vector<std::string> CheckSlicerElements(const cli::ModuleDescription & description);

/** Flags (and positional names and return parameters) of the description that `help` does not mention. */
std::vector<std::string> FlagsMissingFromHelp(const cli::ModuleDescription & description, const std::string & help);

/** True for a parameter holding one displacement field (not a sequence of them): a nonlinear transform, a
 *  vector image or a file whose name speaks of a displacement or deformation field. */
bool IsDisplacementField(const cli::ParameterDescription & parameter);
/** True for a parameter holding a 2D+t sequence (of images or of fields). */
bool IsSequence(const cli::ParameterDescription & parameter);

/** Problems of the displacement-field outputs: each must be `<transform type="nonlinear" reference="X">` with X
 *  an input image of the description. */
std::vector<std::string> CheckDisplacementFieldDeclarations(const cli::ModuleDescription & description);

/** Values of a module's parameters by name (several for a `multiple` parameter), turned into argv. */
class CommandLine
{
public:
  explicit CommandLine(const cli::ModuleDescription & description) : m_Description(&description) {}

  void Set(const std::string & name, const std::string & value) { m_Values[name] = { value }; }
  void SetAll(const std::string & name, std::vector<std::string> values) { m_Values[name] = std::move(values); }
  void Unset(const std::string & name) { m_Values.erase(name); }
  bool Has(const std::string & name) const { return m_Values.count(name) > 0; }
  std::string Get(const std::string & name) const;
  /** Raw arguments appended after the parameters (e.g. an unknown flag). */
  void Append(const std::string & argument) { m_Extra.push_back(argument); }

  /** Flagged parameters in document order as `--longflag value` (`-f value` without long flag; a true boolean
   *  as the bare flag, a false one left out), then positional ones by index, then the raw arguments. */
  std::vector<std::string> Arguments() const;
  /** The shell-like text of Arguments(), for messages. */
  std::string Text() const;

private:
  const cli::ModuleDescription * m_Description;
  std::map<std::string, std::vector<std::string>> m_Values;
  std::vector<std::string> m_Extra;
};

/** The default value of a parameter as a command-line value (booleans as true/false). */
std::optional<std::string> DefaultValue(const cli::ParameterDescription & parameter);

/** The extension a host gives a file for this parameter: the first of `fileExtensions`, else by kind
 *  (.mha for images, .h5 for transforms, .csv for tables, none for directories and other files). */
std::string PreferredExtension(const cli::ParameterDescription & parameter);

/** Files and folders below `folder` (recursively), as paths relative to it, sorted. */
std::vector<std::string> ListTree(const fs::path & folder);

} // namespace uraft::host

#endif
