// Unit tests of the host itself: progress parsing, return-parameter files, command lines, process runs.

#include "uraftSlicerHost.h"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>

namespace
{

using namespace uraft;
using namespace uraft::host;

const char * const TestXml = R"(<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Test</category>
  <title>Host test</title>
  <description>A module description for the host's tests.</description>
  <version>1.0</version>
  <documentation-url>https://example.org</documentation-url>
  <license>BSD</license>
  <contributor>Someone</contributor>
  <acknowledgements>None</acknowledgements>
  <parameters>
    <label>IO</label>
    <description>Files</description>
    <image><name>inputVolume</name><label>Input</label><description>In</description><channel>input</channel><index>0</index></image>
    <transform type="nonlinear" reference="inputVolume"><name>outputField</name><label>Field</label><description>F</description><channel>output</channel><longflag>outputField</longflag></transform>
    <image type="vector"><name>outputDisplacementField</name><label>Field image</label><description>F</description><channel>output</channel><longflag>fieldImage</longflag></image>
    <boolean><name>fast</name><label>Fast</label><description>Go fast</description><flag>f</flag><longflag>fast</longflag><default>false</default></boolean>
    <integer-vector><name>size</name><label>Size</label><description>S</description><longflag>size</longflag><default>3,4</default></integer-vector>
    <double><name>score</name><label>Score</label><description>Returned</description><channel>output</channel></double>
  </parameters>
</executable>)";

TEST(SlicerHostProgress, AcceptsTheProtocol)
{
  const ProgressLog log = ParseProgress("hello\n"
                                        "<filter-start><filter-name>A</filter-name><filter-comment>c &amp; d</filter-comment></filter-start>\n"
                                        "<filter-progress>0</filter-progress>\n"
                                        "<filter-stage-progress>0.5</filter-stage-progress>\n"
                                        "<filter-progress>0.25</filter-progress>\n"
                                        "<filter-progress>1</filter-progress>\n"
                                        "<filter-end><filter-name>A</filter-name><filter-time>0.01</filter-time></filter-end>\n");
  EXPECT_TRUE(log.problems.empty()) << log.problems.front();
  EXPECT_EQ(log.starts, 1);
  EXPECT_EQ(log.ends, 1);
  EXPECT_EQ(log.progress, (std::vector<double>{ 0, 0.25, 1 }));
  EXPECT_EQ(log.stages, (std::vector<double>{ 0.5 }));
  EXPECT_TRUE(ParseProgress("no progress at all\n").Empty());
}

TEST(SlicerHostProgress, FindsProtocolErrors)
{
  const std::string start = "<filter-start><filter-name>A</filter-name></filter-start>\n";
  const std::string end = "<filter-end><filter-name>A</filter-name><filter-time>1</filter-time></filter-end>\n";
  EXPECT_FALSE(ParseProgress(start + "<filter-progress>0.5</filter-progress>\n<filter-progress>0.4</filter-progress>\n" + end)
                 .problems.empty());                                                              // goes back
  EXPECT_FALSE(ParseProgress(start + "<filter-progress>1.5</filter-progress>\n" + end).problems.empty()); // > 1
  EXPECT_FALSE(ParseProgress(start + "<filter-progress>0,5</filter-progress>\n" + end).problems.empty()); // locale
  EXPECT_FALSE(ParseProgress(start + "<filter-progress>0.5\n" + end).problems.empty());                 // unclosed
  EXPECT_FALSE(ParseProgress("<filter-progress>0.5</filter-progress>\n").problems.empty());             // no start
  EXPECT_FALSE(ParseProgress(start).problems.empty());                                                  // no end
  EXPECT_FALSE(ParseProgress(start + "<filter-end><filter-name>B</filter-name></filter-end>\n").problems.empty());
  EXPECT_FALSE(ParseProgress(start + "<filter-bogus>1</filter-bogus>\n" + end).problems.empty());
}

TEST(SlicerHostDescription, ChecksTheSlicerElementsAndFields)
{
  const cli::ModuleDescription d = cli::ModuleDescription::Parse(TestXml);
  EXPECT_TRUE(CheckSlicerElements(d).empty());
  // The vector image output named like a displacement field is not a Slicer transform.
  const std::vector<std::string> problems = CheckDisplacementFieldDeclarations(d);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("outputDisplacementField"), std::string::npos);

  cli::ModuleDescription bare = d;
  bare.license.clear();
  bare.groups[0].parameters[1].label.clear();
  EXPECT_EQ(CheckSlicerElements(bare).size(), 2u);
}

TEST(SlicerHostDescription, FindsFlagsMissingFromHelp)
{
  const cli::ModuleDescription d = cli::ModuleDescription::Parse(TestXml);
  const std::string help = d.Usage("HostTest");
  EXPECT_TRUE(FlagsMissingFromHelp(d, help).empty());
  const std::vector<std::string> missing = FlagsMissingFromHelp(d, "--outputFieldX -fast --help --xml");
  EXPECT_NE(std::find(missing.begin(), missing.end(), "--outputField"), missing.end());
  EXPECT_NE(std::find(missing.begin(), missing.end(), "-f"), missing.end());
  EXPECT_NE(std::find(missing.begin(), missing.end(), "--returnparameterfile"), missing.end());
}

TEST(SlicerHostCommandLine, BuildsArgumentsInDocumentOrder)
{
  const cli::ModuleDescription d = cli::ModuleDescription::Parse(TestXml);
  CommandLine line(d);
  line.Set("inputVolume", "in.mha");
  line.Set("fast", "true");
  line.Set("size", "5,6");
  line.Set("outputField", "out.h5");
  line.Append("--extra");
  EXPECT_EQ(line.Arguments(),
            (std::vector<std::string>{ "--outputField", "out.h5", "--fast", "--size", "5,6", "in.mha", "--extra" }));
  line.Set("fast", "false");
  EXPECT_EQ(line.Arguments().size(), 6u);
  EXPECT_EQ(DefaultValue(*d.Find("size")), "3,4");
  EXPECT_EQ(PreferredExtension(*d.Find("outputField")), ".h5");
}

TEST(SlicerHostReturnParameters, ReadsNameValueLines)
{
  const fs::path file = fs::path(URAFT_BINARY_DIR) / "Testing" / "Temporary" / "host-return.txt";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "score = 0.5\nname = a b = c\n\n";
  const auto values = ReadReturnParameters(file);
  EXPECT_EQ(values.at("score"), "0.5");
  EXPECT_EQ(values.at("name"), "a b = c");
  std::ofstream(file) << "no equals sign\n";
  EXPECT_THROW(ReadReturnParameters(file), std::runtime_error);
  fs::remove(file);
  EXPECT_THROW(ReadReturnParameters(file), std::runtime_error);
}

TEST(SlicerHostProcess, ReportsExitCodesSignalsAndTimeouts)
{
  const ProcessResult ok = RunProcess("/bin/sh", { "-c", "echo out; echo err >&2; exit 3" }, 30);
  EXPECT_TRUE(ok.exited);
  EXPECT_EQ(ok.exitCode, 3);
  EXPECT_EQ(ok.out, "out\n");
  EXPECT_EQ(ok.err, "err\n");
  const ProcessResult aborted = RunProcess("/bin/sh", { "-c", "kill -ABRT $$" }, 30);
  EXPECT_TRUE(aborted.signaled);
  EXPECT_EQ(aborted.signal, SIGABRT);
  const ProcessResult slow = RunProcess("/bin/sleep", { "30" }, 0.5);
  EXPECT_TRUE(slow.timedOut);
  EXPECT_LT(slow.seconds, 10);
  EXPECT_THROW(RunProcess("/no/such/program", {}, 1), std::runtime_error);
}

} // namespace
