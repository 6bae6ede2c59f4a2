// What a Slicer-like host expects of every module it finds in <build>/bin: the description files, the standard
// options, a run from a command line built from the description alone, and usage errors on bad command lines.

#include "uraftHostFixture.h"

#include <sstream>

namespace
{

using namespace uraft;
using namespace uraft::host;

std::string Joined(const std::vector<std::string> & items)
{
  std::string text;
  for (const std::string & item : items)
  {
    text += "\n  " + item;
  }
  return text;
}

TEST(SlicerHostDiscovery, FindsTheProjectModulesByTheirXml)
{
  const std::vector<std::string> names = ModuleNames();
  for (const char * expected : { "SimulateRespiratoryUltrasound", "URAFTRegistration", "URAFTTrain" })
  {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end())
      << expected << " not found in " << ModuleFolder();
  }
  if (!FindModule("RespiratoryMotionCompensation"))
  {
    std::cout << "RespiratoryMotionCompensation is not built yet; its tests skip\n";
  }
  // Test programs have no XML beside them and are not modules.
  EXPECT_EQ(FindModule("URAFTSlicerHostTests"), nullptr);
}

class ModuleContract : public ::testing::TestWithParam<std::string>
{
protected:
  void SetUp() override
  {
    m_Module = FindModule(GetParam());
    ASSERT_NE(m_Module, nullptr);
    ASSERT_TRUE(m_Module->parseError.empty()) << m_Module->xmlFile << ": " << m_Module->parseError;
  }
  const cli::ModuleDescription & Description() const { return m_Module->description; }

  const DiscoveredModule * m_Module = nullptr;
};

TEST_P(ModuleContract, XmlOptionPrintsTheFileBesideTheExecutable)
{
  const ProcessResult result = RunProcess(m_Module->executable, { "--xml" }, 60);
  ASSERT_TRUE(result.exited && result.exitCode == 0) << result.Describe() << ": " << result.err;
  EXPECT_EQ(result.err, "");
  EXPECT_EQ(result.out, m_Module->xml) << "--xml differs from " << m_Module->xmlFile;
}

TEST_P(ModuleContract, HelpMentionsEveryFlag)
{
  const ProcessResult result = RunProcess(m_Module->executable, { "--help" }, 60);
  ASSERT_TRUE(result.exited && result.exitCode == 0) << result.Describe() << ": " << result.err;
  EXPECT_EQ(result.err, "");
  const std::vector<std::string> missing = FlagsMissingFromHelp(Description(), result.out);
  EXPECT_TRUE(missing.empty()) << "--help does not mention:" << Joined(missing) << "\n" << result.out;
  const ProcessResult shortHelp = RunProcess(m_Module->executable, { "-h" }, 60);
  EXPECT_EQ(shortHelp.out, result.out);
}

TEST_P(ModuleContract, HasTheSlicerElements)
{
  const std::vector<std::string> problems = CheckSlicerElements(Description());
  EXPECT_TRUE(problems.empty()) << m_Module->xmlFile << ":" << Joined(problems);
}

TEST_P(ModuleContract, DeclaresDisplacementFieldsAsNonlinearTransforms)
{
  const std::vector<std::string> problems = CheckDisplacementFieldDeclarations(Description());
  EXPECT_TRUE(problems.empty()) << m_Module->xmlFile << ":" << Joined(problems);
}

TEST_P(ModuleContract, RunsFromACommandLineBuiltFromItsDescription)
{
  RunFolder folder;
  CommandLine commandLine = ValidCommandLine(*m_Module, folder);
  commandLine.Append("--echo");
  // The networked modules run against a companion on loopback, as a host would pair them.
  const std::unique_ptr<Companion> companion = StartCompanion(*m_Module, commandLine);
  const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
  EXPECT_TRUE(SucceedsAsAHostExpects(*m_Module, commandLine, result, folder));
  // --echo lists the parsed parameters as name=value lines before the run.
  for (const cli::ParameterDescription * p : Description().Parameters())
  {
    if (commandLine.Has(p->name))
    {
      EXPECT_NE(("\n" + result.out).find("\n" + p->name + "="), std::string::npos) << "--echo does not list " << p->name;
    }
  }
  const ProgressLog progress = ParseProgress(result.out);
  if (progress.Empty())
  {
    std::cout << GetParam() << " reports no progress (<filter-start> ... <filter-end>) on stdout\n";
  }
  else
  {
    EXPECT_EQ(progress.starts, progress.ends);
    if (!progress.progress.empty())
    {
      EXPECT_NEAR(progress.progress.back(), 1.0, 1e-9) << "the last progress value is not 1";
    }
  }
}

// ---- Bad command lines and bad outputs, for every module

class ModuleBadInput : public ModuleContract
{
protected:
  /** The first parameter satisfying `predicate` among the flagged non-return ones, or nullptr. */
  template <typename TPredicate>
  const cli::ParameterDescription * First(TPredicate predicate) const
  {
    for (const cli::ParameterDescription * p : Description().Parameters())
    {
      if (!p->IsReturnParameter() && (!p->longflag.empty() || !p->flag.empty()) && predicate(*p))
      {
        return p;
      }
    }
    return nullptr;
  }
  static bool IsNumeric(const cli::ParameterDescription & p)
  {
    return p.tag == "integer" || p.tag == "float" || p.tag == "double";
  }
  /** Every output path parameter. */
  std::vector<const cli::ParameterDescription *> Outputs() const
  {
    std::vector<const cli::ParameterDescription *> outputs;
    for (const cli::ParameterDescription * p : Description().Parameters())
    {
      if (p->IsOutputPath())
      {
        outputs.push_back(p);
      }
    }
    return outputs;
  }
  /** Input parameters holding an image or a sequence (the files a user is most likely to get wrong). */
  std::vector<const cli::ParameterDescription *> ImageInputs() const
  {
    std::vector<const cli::ParameterDescription *> inputs;
    for (const cli::ParameterDescription * p : Description().Parameters())
    {
      const DataKind kind = KindOf(*p);
      if (p->channel == "input" && (kind == DataKind::Frame || kind == DataKind::MovingFrame ||
                                    kind == DataKind::Sequence || kind == DataKind::FieldSequence))
      {
        inputs.push_back(p);
      }
    }
    return inputs;
  }
  /** Runs the valid command line with `name` set to `value`; expects a clean failure with `exitCode`. */
  void ExpectFailureWith(const std::string & name, const std::string & value, int exitCode)
  {
    RunFolder folder;
    CommandLine commandLine = ValidCommandLine(*m_Module, folder);
    commandLine.Set(name, value);
    const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
    EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, exitCode)) << "--" << name << " " << value;
  }
  /** Replaces each image input in turn by a file made by `make` in in/. */
  void ExpectEachInputFails(const std::function<void(const fs::path & bad, const fs::path & valid)> & make,
                            const std::string & fileName)
  {
    const auto inputs = ImageInputs();
    if (inputs.empty())
    {
      GTEST_SKIP() << GetParam() << " reads no image";
    }
    for (const cli::ParameterDescription * input : inputs)
    {
      SCOPED_TRACE(input->name);
      RunFolder folder;
      CommandLine commandLine = ValidCommandLine(*m_Module, folder);
      const fs::path bad = folder.In() / fileName;
      make(bad, commandLine.Get(input->name));
      commandLine.Set(input->name, bad.string());
      const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
      EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 1)) << "--" << input->longflag << " " << bad;
      EXPECT_NE(result.err.find(fileName), std::string::npos) << "the error does not name the file: " << result.err;
    }
  }
};

TEST_P(ModuleBadInput, UnknownFlag)
{
  RunFolder folder;
  CommandLine commandLine = ValidCommandLine(*m_Module, folder);
  commandLine.Append("--noSuchFlag");
  commandLine.Append("3");
  const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
  EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 2));
}

TEST_P(ModuleBadInput, UnknownShortFlag)
{
  RunFolder folder;
  CommandLine commandLine = ValidCommandLine(*m_Module, folder);
  commandLine.Append("-Q");
  const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
  EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 2));
}

TEST_P(ModuleBadInput, ValueAboveTheMaximum)
{
  const auto * p = First([](const auto & p) { return IsNumeric(p) && p.maximum; });
  if (!p)
  {
    GTEST_SKIP() << "no constrained maximum";
  }
  const double above = *p->maximum + (p->tag == "integer" ? 1.0 : std::max(1.0, std::abs(*p->maximum)));
  std::ostringstream value;
  value.precision(17);
  value << above;
  ExpectFailureWith(p->name, value.str(), 2);
}

TEST_P(ModuleBadInput, ValueBelowTheMinimum)
{
  const auto * p = First([](const auto & p) { return IsNumeric(p) && p.minimum; });
  if (!p)
  {
    GTEST_SKIP() << "no constrained minimum";
  }
  const double below = *p->minimum - (p->tag == "integer" ? 1.0 : std::max(1.0, std::abs(*p->minimum)));
  std::ostringstream value;
  value.precision(17);
  value << below;
  ExpectFailureWith(p->name, value.str(), 2);
}

TEST_P(ModuleBadInput, ValueOutsideTheEnumeration)
{
  const auto * p = First([](const auto & p) { return !p.elements.empty(); });
  if (!p)
  {
    GTEST_SKIP() << "no enumeration";
  }
  ExpectFailureWith(p->name, "noSuchChoice", 2);
}

TEST_P(ModuleBadInput, NotANumber)
{
  const auto * p = First([](const auto & p) { return IsNumeric(p); });
  if (!p)
  {
    GTEST_SKIP() << "no numeric parameter";
  }
  ExpectFailureWith(p->name, "1.5abc", 2);
}

TEST_P(ModuleBadInput, UnwritableOutputFailsBeforeAnyWork)
{
  const auto outputs = Outputs();
  if (outputs.empty())
  {
    GTEST_SKIP() << "no output file";
  }
  for (const cli::ParameterDescription * output : outputs)
  {
    SCOPED_TRACE(output->name);
    for (const std::string where : { "folder-that-does-not-exist", "a-file" })
    {
      RunFolder folder;
      CommandLine commandLine = ValidCommandLine(*m_Module, folder);
      WriteText(folder.In() / "a-file", "not a folder\n");
      const fs::path parent = where == "a-file" ? folder.In() / "a-file" : folder.Out() / where;
      commandLine.Set(output->name, (parent / ("output" + PreferredExtension(*output))).string());
      const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
      EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 1)) << commandLine.Get(output->name);
      EXPECT_EQ(ParseProgress(result.out).starts, 0) << "work started before the outputs were checked";
      EXPECT_LT(result.seconds, 30.0) << "the bad output was not detected at once";
    }
  }
}

TEST_P(ModuleBadInput, OutputPathIsAFolder)
{
  const auto outputs = Outputs();
  bool tested = false;
  for (const cli::ParameterDescription * output : outputs)
  {
    if (output->tag == "directory")
    {
      continue;
    }
    SCOPED_TRACE(output->name);
    tested = true;
    RunFolder folder;
    CommandLine commandLine = ValidCommandLine(*m_Module, folder);
    fs::create_directories(folder.Out() / "a-folder.mha");
    folder.AddHostMade("a-folder.mha");
    commandLine.Set(output->name, (folder.Out() / "a-folder.mha").string());
    const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
    EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 1));
    EXPECT_EQ(ParseProgress(result.out).starts, 0) << "work started before the outputs were checked";
  }
  if (!tested)
  {
    GTEST_SKIP() << "no output file";
  }
}

TEST_P(ModuleBadInput, OutputFolderIsAFile)
{
  bool tested = false;
  for (const cli::ParameterDescription * output : Outputs())
  {
    if (output->tag != "directory")
    {
      continue;
    }
    SCOPED_TRACE(output->name);
    tested = true;
    RunFolder folder;
    CommandLine commandLine = ValidCommandLine(*m_Module, folder);
    WriteText(folder.In() / "a-file", "not a folder\n");
    commandLine.Set(output->name, (folder.In() / "a-file").string());
    const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
    EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 1));
    EXPECT_EQ(ParseProgress(result.out).starts, 0) << "work started before the outputs were checked";
  }
  if (!tested)
  {
    GTEST_SKIP() << "no output folder";
  }
}

TEST_P(ModuleBadInput, UnwritableReturnParameterFile)
{
  RunFolder folder;
  const CommandLine commandLine = ValidCommandLine(*m_Module, folder);
  std::vector<std::string> args = commandLine.Arguments();
  args.push_back("--returnparameterfile");
  args.push_back((folder.Out() / "folder-that-does-not-exist" / "return.txt").string());
  const ProcessResult result = RunProcess(m_Module->executable, args, 60);
  EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 1));
  EXPECT_EQ(ParseProgress(result.out).starts, 0) << "work started before the outputs were checked";
}

TEST_P(ModuleBadInput, MissingInputFile)
{
  const auto inputs = ImageInputs();
  if (inputs.empty())
  {
    GTEST_SKIP() << GetParam() << " reads no image";
  }
  for (const cli::ParameterDescription * input : inputs)
  {
    SCOPED_TRACE(input->name);
    RunFolder folder;
    CommandLine commandLine = ValidCommandLine(*m_Module, folder);
    const fs::path missing = folder.In() / "missing-input.mha";
    commandLine.Set(input->name, missing.string());
    const ProcessResult result = RunHosted(*m_Module, commandLine, folder);
    EXPECT_TRUE(FailsCleanly(*m_Module, result, folder, 1));
    EXPECT_NE(result.err.find("missing-input.mha"), std::string::npos) << result.err;
  }
}

TEST_P(ModuleBadInput, TruncatedMetaImage)
{
  ExpectEachInputFails(
    [](const fs::path & path, const fs::path & valid) {
      // Half of a valid input: a complete header, half of the pixels.
      Truncate(valid, path, 0.5);
    },
    "truncated.mha");
}

TEST_P(ModuleBadInput, TruncatedMetaImageHeader)
{
  ExpectEachInputFails([](const fs::path & path, const fs::path & valid) { Truncate(valid, path, 0.01); },
                       "cut-header.mha");
}

TEST_P(ModuleBadInput, TextFileAsImage)
{
  ExpectEachInputFails(
    [](const fs::path & path, const fs::path &) { WriteText(path, "This is a text file, not an image.\nSecond line.\n"); },
    "text.mha");
}

TEST_P(ModuleBadInput, TextFileWithPngExtension)
{
  ExpectEachInputFails([](const fs::path & path, const fs::path &) { WriteText(path, "not a PNG\n"); }, "text.png");
}

TEST_P(ModuleBadInput, EmptyFile)
{
  ExpectEachInputFails([](const fs::path & path, const fs::path &) { WriteText(path, ""); }, "empty.nrrd");
}

TEST_P(ModuleBadInput, FolderAsImage)
{
  ExpectEachInputFails([](const fs::path & path, const fs::path &) { fs::create_directories(path); }, "a-folder.mha");
}

INSTANTIATE_TEST_SUITE_P(Modules, ModuleContract, ::testing::ValuesIn(ModuleNames()),
                         [](const auto & info) { return info.param; });
INSTANTIATE_TEST_SUITE_P(Modules, ModuleBadInput, ::testing::ValuesIn(ModuleNames()),
                         [](const auto & info) { return info.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ModuleContract);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ModuleBadInput);

} // namespace
