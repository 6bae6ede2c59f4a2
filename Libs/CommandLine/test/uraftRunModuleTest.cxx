#include "uraftCommandLine.h"
#include "uraftTestModule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

using uraft::cli::Arguments;
using uraft::cli::RunModule;
using uraft::cli::UsageError;

namespace
{

// Runs a module with std::cout and std::cerr captured.
struct ModuleRun
{
  int exitCode = -1;
  std::string out;
  std::string err;
  bool bodyCalled = false;
};

ModuleRun RunTestModule(std::vector<std::string> args, const std::function<int(Arguments &)> & body = {})
{
  args.insert(args.begin(), "/opt/uraft/bin/TestRegistration");
  std::vector<char *> argv;
  for (std::string & arg : args)
  {
    argv.push_back(arg.data());
  }
  argv.push_back(nullptr);

  ModuleRun run;
  std::ostringstream out;
  std::ostringstream err;
  std::streambuf * const oldOut = std::cout.rdbuf(out.rdbuf());
  std::streambuf * const oldErr = std::cerr.rdbuf(err.rdbuf());
  run.exitCode = RunModule(TestModuleXML, static_cast<int>(args.size()), argv.data(), [&](Arguments & arguments) {
    run.bodyCalled = true;
    return body ? body(arguments) : 0;
  });
  std::cout.rdbuf(oldOut);
  std::cerr.rdbuf(oldErr);
  run.out = out.str();
  run.err = err.str();
  return run;
}

std::string ReadFile(const std::filesystem::path & path)
{
  std::ifstream stream(path);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

void ExpectOneErrorLine(const ModuleRun & run, const std::string & message)
{
  EXPECT_EQ(run.err, "TestRegistration: error: " + message + "\n");
}

} // namespace

TEST(CommandLineRunModule, RunsTheBody)
{
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "-i", "3" }, [](Arguments & arguments) {
    EXPECT_EQ(arguments.GetInt("iterations"), 3);
    std::cout << "working\n";
    return 0;
  });
  EXPECT_EQ(run.exitCode, 0);
  EXPECT_TRUE(run.bodyCalled);
  EXPECT_EQ(run.out, "working\n");
  EXPECT_EQ(run.err, "");
}

TEST(CommandLineRunModule, PassesTheBodyExitCode)
{
  EXPECT_EQ(RunTestModule({ "a.mha", "b.mha" }, [](Arguments &) { return 3; }).exitCode, 3);
}

TEST(CommandLineRunModule, HelpPrintsUsage)
{
  for (const char * flag : { "--help", "-h" })
  {
    const ModuleRun run = RunTestModule({ flag });
    EXPECT_EQ(run.exitCode, 0);
    EXPECT_FALSE(run.bodyCalled);
    EXPECT_NE(run.out.find("Test Registration (version 1.2.3)"), std::string::npos);
    EXPECT_NE(run.out.find("Usage: TestRegistration [options] <fixedImage> <movingImage>"), std::string::npos);
    EXPECT_EQ(run.err, "");
  }
  // --help wins over a bad command line.
  EXPECT_EQ(RunTestModule({ "--nonsense", "--help" }).exitCode, 0);
}

TEST(CommandLineRunModule, XmlPrintsTheDescriptionExactly)
{
  const ModuleRun run = RunTestModule({ "--xml" });
  EXPECT_EQ(run.exitCode, 0);
  EXPECT_FALSE(run.bodyCalled);
  EXPECT_EQ(run.out, TestModuleXML);
}

TEST(CommandLineRunModule, VersionPrintsTheModulesVersion)
{
  const ModuleRun run = RunTestModule({ "--version" });
  EXPECT_EQ(run.exitCode, 0);
  EXPECT_FALSE(run.bodyCalled);
  EXPECT_EQ(run.out, "TestRegistration version 1.2.3\n");
  EXPECT_EQ(run.err, "");
}

TEST(CommandLineRunModule, UsageErrorsExitWithTwo)
{
  const ModuleRun unknown = RunTestModule({ "a.mha", "b.mha", "--colour" });
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_FALSE(unknown.bodyCalled);
  ExpectOneErrorLine(unknown, "unknown flag --colour");

  const ModuleRun missing = RunTestModule({ "a.mha" });
  EXPECT_EQ(missing.exitCode, 2);
  ExpectOneErrorLine(missing, "missing required argument <movingImage>");

  const ModuleRun range = RunTestModule({ "a.mha", "b.mha", "--iterations=0" });
  EXPECT_EQ(range.exitCode, 2);
  ExpectOneErrorLine(range, "--iterations must be at least 1, got 0");

  const ModuleRun standard = RunTestModule({ "a.mha", "b.mha", "--returnparameterfile" });
  EXPECT_EQ(standard.exitCode, 2);
  ExpectOneErrorLine(standard, "missing value for --returnparameterfile");
}

TEST(CommandLineRunModule, MissingRequiredParameterInBodyExitsWithTwo)
{
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha" }, [](Arguments & arguments) {
    return static_cast<int>(arguments.GetDouble("learningRate"));
  });
  EXPECT_EQ(run.exitCode, 2);
  ExpectOneErrorLine(run, "missing required parameter --learningRate");
}

TEST(CommandLineRunModule, ExceptionsExitWithOneOnOneLine)
{
  const ModuleRun failure = RunTestModule({ "a.mha", "b.mha" }, [](Arguments &) -> int {
    throw std::runtime_error("/src/itkImageFileReader.hxx:120:\nITK ERROR: Could not read a.mha");
  });
  EXPECT_EQ(failure.exitCode, 1);
  ExpectOneErrorLine(failure, "/src/itkImageFileReader.hxx:120: ITK ERROR: Could not read a.mha");

  const ModuleRun unknown = RunTestModule({ "a.mha", "b.mha" }, [](Arguments &) -> int { throw 42; });
  EXPECT_EQ(unknown.exitCode, 1);
  ExpectOneErrorLine(unknown, "unknown error");
}

TEST(CommandLineRunModule, EchoPrintsParsedValues)
{
  const ModuleRun run = RunTestModule({ "--echo", "a.mha", "b.mha", "--gpu", "--mode=supervised" });
  EXPECT_EQ(run.exitCode, 0);
  EXPECT_TRUE(run.bodyCalled);
  for (const char * line : { "fixedImage=a.mha\n", "movingImage=b.mha\n", "useGPU=true\n", "mode=supervised\n",
                             "iterations=12\n" })
  {
    EXPECT_NE(run.out.find(line), std::string::npos) << line;
  }
  EXPECT_EQ(run.out.find("learningRate="), std::string::npos); // no value
}

TEST(CommandLineRunModule, IgnoresProcessInformationAddress)
{
  EXPECT_EQ(RunTestModule({ "--processinformationaddress", "0x1234", "a.mha", "b.mha" }).exitCode, 0);
  EXPECT_EQ(RunTestModule({ "--processinformationaddress=0x1234", "a.mha", "b.mha" }).exitCode, 0);
}

TEST(CommandLineRunModule, WritesReturnParameterFile)
{
  const ScopedTemporaryFolder folder("return");
  const std::filesystem::path file = folder.Path() / "results.txt";
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "--returnparameterfile", file.string() }, [](Arguments & a) {
    a.SetReturnValue("frameCount", std::string("40"));
    a.SetReturnValue("meanDisplacement", 1.5);
    return 0;
  });
  EXPECT_EQ(run.exitCode, 0);
  EXPECT_EQ(ReadFile(file), "meanDisplacement = 1.5\nframeCount = 40\n"); // document order
  // Only the file itself is left in the folder.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.Path()), {}), 1);
}

TEST(CommandLineRunModule, NoReturnParameterFileAfterFailure)
{
  const ScopedTemporaryFolder folder("return-failure");
  const std::filesystem::path file = folder.Path() / "results.txt";
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "--returnparameterfile=" + file.string() }, [](Arguments & a) {
    a.SetReturnValue("frameCount", 1.0);
    return 1;
  });
  EXPECT_EQ(run.exitCode, 1);
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_TRUE(std::filesystem::is_empty(folder.Path()));
}

TEST(CommandLineRunModule, RejectsUnwritableOutputBeforeWork)
{
  const ScopedTemporaryFolder folder("unwritable");
  const std::filesystem::path output = folder.Path() / "no-such-folder" / "warped.mha";
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "--warped", output.string() });
  EXPECT_EQ(run.exitCode, 1);
  EXPECT_FALSE(run.bodyCalled);
  ExpectOneErrorLine(run, "cannot write " + output.string() + ": folder " + output.parent_path().string() +
                            " does not exist");

  const ModuleRun folderAsFile = RunTestModule({ "a.mha", "b.mha", "-t", folder.Path().string() });
  EXPECT_EQ(folderAsFile.exitCode, 1);
  EXPECT_FALSE(folderAsFile.bodyCalled);

  const ModuleRun returnFile = RunTestModule({ "a.mha", "b.mha", "--returnparameterfile", output.string() });
  EXPECT_EQ(returnFile.exitCode, 1);
  EXPECT_FALSE(returnFile.bodyCalled);
}

TEST(CommandLineRunModule, AcceptsWritableOutputsAndLeavesNothingBehind)
{
  const ScopedTemporaryFolder folder("writable");
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "--warped", (folder.Path() / "w.mha").string(),
                                  "--workDirectory", folder.Path().string(), "--metrics",
                                  (folder.Path() / "m.csv").string() });
  EXPECT_EQ(run.exitCode, 0) << run.err;
  EXPECT_TRUE(run.bodyCalled);
  EXPECT_TRUE(std::filesystem::is_empty(folder.Path()));
}

TEST(CommandLineRunModule, RejectsAFolderNobodyCanWriteIn)
{
  // /proc takes no new files, not even from root (how CI runs).
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "-t", "/proc/uraft-t.h5" });
  EXPECT_EQ(run.exitCode, 1);
  EXPECT_FALSE(run.bodyCalled);
  ExpectOneErrorLine(run, "cannot write /proc/uraft-t.h5: No such file or directory");
  if (::geteuid() != 0) // a read-only folder, for other users
  {
    const ScopedTemporaryFolder folder("read-only");
    std::filesystem::permissions(folder.Path(),
                                 std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    const ModuleRun readOnly = RunTestModule({ "a.mha", "b.mha", "-t", (folder.Path() / "t.h5").string() });
    std::filesystem::permissions(folder.Path(), std::filesystem::perms::owner_all);
    EXPECT_EQ(readOnly.exitCode, 1);
    EXPECT_FALSE(readOnly.bodyCalled);
    EXPECT_NE(readOnly.err.find("Permission denied"), std::string::npos) << readOnly.err;
  }
}

namespace
{
// Every entry of a folder, hidden ones included.
std::vector<std::string> Entries(const std::filesystem::path & folder)
{
  std::vector<std::string> names;
  for (const auto & entry : std::filesystem::recursive_directory_iterator(folder))
  {
    names.push_back(std::filesystem::relative(entry.path(), folder).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}
} // namespace

TEST(CommandLineRunModule, OutputsAreWrittenToTemporariesAndAppearOnlyAtTheEnd)
{
  const ScopedTemporaryFolder folder("temporaries");
  const auto warped = folder.Path() / "w.mha";
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "--warped", warped.string() }, [&](Arguments & a) {
    EXPECT_NE(std::filesystem::path(a.GetString("warpedImage")), warped);
    EXPECT_EQ(std::filesystem::path(a.GetString("warpedImage")).filename(), "w.mha"); // writers choose by extension
    std::ofstream(a.GetString("warpedImage")) << "image";
    EXPECT_FALSE(std::filesystem::exists(warped));
    return 0;
  });
  EXPECT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(ReadFile(warped), "image");
  EXPECT_EQ(Entries(folder.Path()), std::vector<std::string>{ "w.mha" });
}

TEST(CommandLineRunModule, AFailingOutputLeavesNoOutputOfTheRun)
{
  // The module writes its outputs one by one; each in turn fails (the writer throws), after the ones before it
  // were written. Nothing of the run may remain, hidden temporaries included.
  const std::vector<std::string> outputs{ "outputTransform", "warpedImage", "metricsTable" };
  for (std::size_t failing = 0; failing <= outputs.size(); ++failing)
  {
    const ScopedTemporaryFolder folder("all-or-nothing-" + std::to_string(failing));
    const ModuleRun run = RunTestModule(
      { "a.mha", "b.mha", "-t", (folder.Path() / "t.h5").string(), "--warped", (folder.Path() / "w.mha").string(),
        "--metrics", (folder.Path() / "m.csv").string(), "--returnparameterfile",
        (folder.Path() / "return.txt").string() },
      [&](Arguments & a) {
        for (std::size_t i = 0; i < outputs.size(); ++i)
        {
          if (i == failing)
          {
            throw std::runtime_error("cannot write " + a.GetString(outputs[i]));
          }
          std::ofstream(a.GetString(outputs[i])) << outputs[i];
        }
        a.SetReturnValue("frameCount", 3.0);
        return 0;
      });
    if (failing < outputs.size())
    {
      EXPECT_EQ(run.exitCode, 1) << failing;
      EXPECT_EQ(Entries(folder.Path()), std::vector<std::string>{}) << "output " << outputs[failing] << " failed";
    }
    else
    {
      EXPECT_EQ(run.exitCode, 0) << run.err;
      EXPECT_EQ(Entries(folder.Path()), (std::vector<std::string>{ "m.csv", "return.txt", "t.h5", "w.mha" }));
    }
  }

  // A body that reports failure by its exit code leaves nothing either.
  const ScopedTemporaryFolder folder("all-or-nothing-exit-code");
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "--warped", (folder.Path() / "w.mha").string() },
                                      [&](Arguments & a) {
                                        std::ofstream(a.GetString("warpedImage")) << "image";
                                        return 3;
                                      });
  EXPECT_EQ(run.exitCode, 3);
  EXPECT_EQ(Entries(folder.Path()), std::vector<std::string>{});
}

TEST(CommandLineRunModule, RejectsAnUnsupportedOutputExtensionBeforeWork)
{
  const ScopedTemporaryFolder folder("extension");
  const auto table = folder.Path() / "m.xyz";
  const ModuleRun run = RunTestModule({ "a.mha", "b.mha", "--metrics", table.string() });
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_FALSE(run.bodyCalled);
  ExpectOneErrorLine(run, "--metrics " + table.string() + ": unsupported file type (use one of .csv,.tsv)");
  EXPECT_EQ(Entries(folder.Path()), std::vector<std::string>{});
  // Extensions compare without case; an output without fileExtensions takes any name.
  EXPECT_EQ(RunTestModule({ "a.mha", "b.mha", "--metrics", (folder.Path() / "M.CSV").string(), "--warped",
                            (folder.Path() / "w.anything").string() })
              .exitCode,
            0);
}

TEST(CommandLineRunModule, OutputsWrittenAsTheModuleGoesStayWhereTheyAreNamed)
{
  const ScopedTemporaryFolder folder("as-written");
  const auto warped = folder.Path() / "w.mha";
  std::string args[] = { "/opt/uraft/bin/TestRegistration", "a.mha", "b.mha", "--warped", warped.string() };
  char * argv[] = { args[0].data(), args[1].data(), args[2].data(), args[3].data(), args[4].data(), nullptr };
  const int exitCode = RunModule(
    TestModuleXML, 5, argv,
    [&](Arguments & a) {
      EXPECT_EQ(std::filesystem::path(a.GetString("warpedImage")), warped);
      return 0;
    },
    uraft::cli::OutputCommit::AsWritten);
  EXPECT_EQ(exitCode, 0);
}
