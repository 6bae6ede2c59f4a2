#ifndef uraftCommandLine_h
#define uraftCommandLine_h

#include "uraftModuleDescription.h"

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace uraft::cli
{

/** A command line that does not match the module description (unknown flag, bad value, missing parameter). */
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** The values of a module's parameters, parsed from argv against its ModuleDescription. */
class Arguments
{
public:
  Arguments(ModuleDescription description, std::map<std::string, std::string> values);

  const ModuleDescription & Description() const { return m_Description; }

  /** True if the parameter was given on the command line. */
  bool WasGiven(std::string_view name) const;
  /** True if it was given or has a default value. */
  bool HasValue(std::string_view name) const;

  // Typed access; throw UsageError when a parameter without default was not given ("missing required
  // parameter --name"), and std::logic_error for a name the description does not declare.
  std::string GetString(std::string_view name) const;
  int GetInt(std::string_view name) const;
  double GetDouble(std::string_view name) const;
  bool GetBool(std::string_view name) const;
  std::vector<int> GetIntVector(std::string_view name) const;       ///< comma-separated values
  std::vector<double> GetDoubleVector(std::string_view name) const; ///< comma-separated (also `point`)
  std::vector<std::string> GetStringVector(std::string_view name) const;

  /** Sets a return parameter (an output scalar of the description); written by RunModule on success. */
  void SetReturnValue(std::string_view name, const std::string & value);
  void SetReturnValue(std::string_view name, double value);
  const std::map<std::string, std::string> & ReturnValues() const { return m_ReturnValues; }

  /** Gives a parameter another value: RunModule points each output file at its temporary file. */
  void Redirect(std::string_view name, std::string value);

private:
  const ParameterDescription & Declared(std::string_view name) const;

  ModuleDescription m_Description;
  std::map<std::string, std::string> m_Values;
  std::map<std::string, std::string> m_ReturnValues;
};

/** Parses argv (without argv[0]) against the description. Accepts `--name value`, `--name=value`, `-f value`,
 *  boolean switches (`--flag`, `--flag=true|false`) and index parameters. Checks types, constraints and
 *  enumerations. Throws UsageError with a one-line message. Does not handle the standard flags below. */
Arguments ParseArguments(const ModuleDescription & description, const std::vector<std::string> & args);

/** When a module's output files move into place. */
enum class OutputCommit
{
  /** Every output file is written to a temporary file, and all of them are moved into place only once the module
   *  succeeded; should any fail, none is left behind. */
  AllAtTheEnd,
  /** The module writes its outputs where they are named, each atomically, as it goes (a training's log and
   *  checkpoints, which a long run writes and a resumed one reads). */
  AsWritten
};

/** Runs a command-line module described by `xml`:
 *  - `--help`/`-h` prints the usage, `--xml` prints the description, `--version` the module's version; all exit 0;
 *  - `--echo` prints the parsed arguments, `--returnparameterfile FILE` receives `name = value` lines for the
 *    return parameters, `--processinformationaddress ADDR` is accepted and ignored;
 *  - every output path given is checked writable, and its extension against the description's fileExtensions,
 *    before `body` runs; output files are committed as `commit` says;
 *  - a UsageError gives `<executable>: error: <message>` on stderr and exit code 2; any other exception
 *    (std::exception, including itk::ExceptionObject) gives a one-line error and exit code 1. Nothing aborts.
 *  Returns the process exit code. */
int RunModule(std::string_view xml, int argc, char * argv[], const std::function<int(Arguments &)> & body,
              OutputCommit commit = OutputCommit::AllAtTheEnd);

} // namespace uraft::cli

#endif
