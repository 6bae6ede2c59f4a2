#ifndef uraftHostFixture_h
#define uraftHostFixture_h

// Test data and GoogleTest checks of the Slicer-like host: inputs made by the project's own simulator module,
// command lines built from a module's description, and the expectations on a run that fails.

#include "uraftSlicerHost.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <set>

namespace uraft::host
{

/** The folder holding the modules: $URAFT_MODULE_FOLDER if set, else <build>/bin. */
fs::path ModuleFolder();

/** The modules of ModuleFolder(), discovered once per process. */
const std::vector<DiscoveredModule> & Modules();
/** The discovered module called `name`, or nullptr. */
const DiscoveredModule * FindModule(const std::string & name);
/** Names of the discovered modules (for parameterized tests). */
std::vector<std::string> ModuleNames();

/** Inputs shared by the tests, made once and cached under the build tree: a simulated 2D+t sequence
 *  (SimulateRespiratoryUltrasound), its ground-truth fields, and frames extracted from it. */
class HostData
{
public:
  static HostData & Get();

  /** The simulated sequence (lung, 80 x 72 px, 16 frames at 8 fps), written with `extension` (".igs.mha",
   *  ".nrrd", ".mp4", ...). */
  fs::path Sequence(const std::string & extension = ".igs.mha");
  /** The ground-truth displacement fields of the sequence (3-D image of 2-D vectors). */
  fs::path FieldSequence(const std::string & extension = ".mha");
  /** Frame 0 ("fixed", `moving` false) or frame 3 ("moving") of the sequence as a 2-D image. */
  fs::path Frame(bool moving, const std::string & extension = ".mha");
  /** The ground-truth displacement of frame 3 on frame 0's grid (".h5" transform or vector image). */
  fs::path Field(const std::string & extension = ".mha");
  /** A tiny model trained by URAFTTrain (2 steps, 64 px crops), or an empty path when the module is absent. */
  fs::path Model();

  const fs::path & Folder() const { return m_Folder; }

private:
  HostData();
  fs::path Derived(const std::string & name, const std::function<void(const fs::path &)> & make);

  fs::path m_Folder;
};

/** A folder of one test: in/ for the inputs it makes, out/ for the module's outputs; removed when the test
 *  passed. */
class RunFolder
{
public:
  RunFolder();
  ~RunFolder();
  const fs::path & In() const { return m_In; }
  const fs::path & Out() const { return m_Out; }
  /** Entries of out/ the host made itself (an output folder given to a module); a failed run may leave only
   *  these. */
  const std::set<std::string> & HostMade() const { return m_HostMade; }
  void AddHostMade(const std::string & relative) { m_HostMade.insert(relative); }

private:
  fs::path m_Root;
  fs::path m_In;
  fs::path m_Out;
  std::set<std::string> m_HostMade;
};

/** What the host gives a parameter it has no data for: nullopt leaves it out. */
using Override = std::function<std::optional<std::string>(const cli::ParameterDescription &)>;

/** A command line a Slicer-like host would build from the description: every input made from HostData by
 *  parameter kind, name and fileExtensions (a missing kind, such as a model file, is left out), every output a
 *  path in out/, every scalar its default, then the small settings of the project's modules (few frames, two
 *  training steps, a demons method, one thread) so that every module runs in seconds. */
CommandLine ValidCommandLine(const DiscoveredModule & module, RunFolder & folder);

/** What a networked module runs against on loopback, stopped and waited for when destroyed. */
class Companion
{
public:
  virtual ~Companion() = default;
};

/** For the networked modules, a companion and the command-line settings that reach it: a replay server of
 *  HostData's sequence for LiveRespiratoryMotionCompensation (--inputServer, --reconnect, three frames, a free
 *  --outputPort), a client that reads until the end for URAFTReplayServer (a free --port). Null for the others. */
std::unique_ptr<Companion> StartCompanion(const DiscoveredModule & module, CommandLine & commandLine);

/** The kind of data a parameter holds, as the host sees it. */
enum class DataKind
{
  None,
  Frame,
  MovingFrame,
  Sequence,
  Field,
  FieldSequence,
  Model,
  Folder,
  Other
};
DataKind KindOf(const cli::ParameterDescription & parameter);

/** Runs the module with `--returnparameterfile out/return.txt` appended. */
ProcessResult RunHosted(const DiscoveredModule & module, const CommandLine & commandLine, const RunFolder & folder,
                  double timeoutSeconds = 900.0);

/** The expectations on a failing run: the exit code of its kind of failure (2 for a usage error, 1 for input or
 *  output the module cannot use; RunModule), not a signal nor the timeout, exactly one line on stderr, starting
 *  `<Name>: error: `, without a stack trace or "terminate called", and nothing left in out/ but what the host made. */
::testing::AssertionResult FailsCleanly(const DiscoveredModule & module, const ProcessResult & result,
                                        const RunFolder & folder, int exitCode);

/** Either a clean failure or a success whose outputs (all in out/) can be read and hold finite values and whose
 *  return parameters are all present. Meant for unusual but legal input (constant or tiny images). */
::testing::AssertionResult SucceedsOrFailsCleanly(const DiscoveredModule & module, const CommandLine & commandLine,
                                                  const ProcessResult & result, const RunFolder & folder);

/** The checks of a successful run: exit 0, well-formed monotone progress, every declared return parameter in
 *  the return-parameter file, every output written and readable (images, sequences, fields with finite
 *  values; a field on the grid of its reference image), no hidden partial file left in out/. */
::testing::AssertionResult SucceedsAsAHostExpects(const DiscoveredModule & module, const CommandLine & commandLine,
                                                  const ProcessResult & result, const RunFolder & folder);

/** Writes `text` to `path`. */
void WriteText(const fs::path & path, const std::string & text);
/** Copies `from` to `to` keeping only the first `fraction` of its bytes. */
void Truncate(const fs::path & from, const fs::path & to, double fraction);

} // namespace uraft::host

#endif
