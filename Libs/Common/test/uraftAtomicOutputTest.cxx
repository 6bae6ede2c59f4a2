#include "uraftAtomicOutput.h"
#include "uraftScopedTemporaryFolder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;
using uraft::AtomicOutput;
using uraft::CheckWritable;

namespace
{

void WriteText(const fs::path & path, const std::string & text)
{
  std::ofstream(path) << text;
}

std::string ReadText(const fs::path & path)
{
  std::ifstream stream(path);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

size_t EntryCount(const fs::path & folder)
{
  return static_cast<size_t>(std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
}

} // namespace

TEST(CommandLineAtomicOutput, TemporaryPathIsHiddenBesideTheTarget)
{
  const ScopedTemporaryFolder folder("atomic-path");
  const AtomicOutput output(folder.Path() / "field.mha");
  const fs::path temporary = output.TemporaryPath();
  EXPECT_EQ(temporary.filename(), "field.mha");
  EXPECT_EQ(temporary.parent_path().parent_path(), folder.Path());
  const std::string hidden = temporary.parent_path().filename().string();
  EXPECT_EQ(hidden.rfind(".field.mha.partial-" + std::to_string(::getpid()) + "-", 0), 0u) << hidden;
  EXPECT_TRUE(fs::is_directory(temporary.parent_path()));
}

TEST(CommandLineAtomicOutput, CommitMovesTheFileIntoPlace)
{
  const ScopedTemporaryFolder folder("atomic-commit");
  const fs::path target = folder.Path() / "result.txt";
  WriteText(target, "old");
  {
    AtomicOutput output(target);
    WriteText(output.TemporaryPath(), "new");
    EXPECT_EQ(ReadText(target), "old"); // untouched until the commit
    output.Commit();
    EXPECT_EQ(ReadText(target), "new");
  }
  EXPECT_EQ(ReadText(target), "new");
  EXPECT_EQ(EntryCount(folder.Path()), 1u);
}

TEST(CommandLineAtomicOutput, CommitMovesCompanionFiles)
{
  const ScopedTemporaryFolder folder("atomic-pair");
  const fs::path target = folder.Path() / "frame.mhd";
  {
    AtomicOutput output(target);
    WriteText(output.TemporaryPath(), "ElementDataFile = frame.raw\n");
    WriteText(output.TemporaryPath().parent_path() / "frame.raw", "pixels");
    output.Commit();
  }
  EXPECT_EQ(ReadText(target), "ElementDataFile = frame.raw\n");
  EXPECT_EQ(ReadText(folder.Path() / "frame.raw"), "pixels");
  EXPECT_EQ(EntryCount(folder.Path()), 2u);
}

TEST(CommandLineAtomicOutput, RollsBackWithoutCommit)
{
  const ScopedTemporaryFolder folder("atomic-rollback");
  const fs::path target = folder.Path() / "frame.mhd";
  WriteText(target, "previous");
  try
  {
    AtomicOutput output(target);
    WriteText(output.TemporaryPath(), "header");
    WriteText(output.TemporaryPath().parent_path() / "frame.raw", "half the pixels");
    throw std::runtime_error("writer failed");
  }
  catch (const std::runtime_error &)
  {
  }
  EXPECT_EQ(ReadText(target), "previous");
  EXPECT_FALSE(fs::exists(folder.Path() / "frame.raw"));
  EXPECT_EQ(EntryCount(folder.Path()), 1u);
}

TEST(CommandLineAtomicOutput, CommitWithoutWritingFails)
{
  const ScopedTemporaryFolder folder("atomic-empty");
  AtomicOutput output(folder.Path() / "nothing.txt");
  EXPECT_THROW(output.Commit(), std::runtime_error);
}

TEST(CommandLineAtomicOutput, TwoOutputsForOneTargetDoNotCollide)
{
  const ScopedTemporaryFolder folder("atomic-two");
  const AtomicOutput first(folder.Path() / "a.txt");
  const AtomicOutput second(folder.Path() / "a.txt");
  EXPECT_NE(first.TemporaryPath(), second.TemporaryPath());
}

TEST(CommandLineAtomicOutput, RejectsBadTargets)
{
  const ScopedTemporaryFolder folder("atomic-bad");
  EXPECT_THROW(AtomicOutput(folder.Path() / "missing" / "a.txt"), std::runtime_error);
  EXPECT_THROW(AtomicOutput(folder.Path()), std::runtime_error);
  EXPECT_THROW(AtomicOutput(""), std::runtime_error);
}

TEST(CommandLineCheckWritable, AcceptsWritablePathsAndLeavesNothing)
{
  const ScopedTemporaryFolder folder("writable-check");
  EXPECT_NO_THROW(CheckWritable(folder.Path() / "new.mha"));
  WriteText(folder.Path() / "existing.mha", "x");
  EXPECT_NO_THROW(CheckWritable(folder.Path() / "existing.mha"));
  EXPECT_EQ(EntryCount(folder.Path()), 1u);
  EXPECT_EQ(ReadText(folder.Path() / "existing.mha"), "x");
}

TEST(CommandLineCheckWritable, NamesThePathAndTheReason)
{
  const ScopedTemporaryFolder folder("writable-reason");
  const fs::path missing = folder.Path() / "missing" / "a.mha";
  try
  {
    CheckWritable(missing);
    FAIL();
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_EQ(std::string(error.what()),
              "cannot write " + missing.string() + ": folder " + missing.parent_path().string() + " does not exist");
  }
  EXPECT_THROW(CheckWritable(folder.Path()), std::runtime_error);
  WriteText(folder.Path() / "file", "x");
  EXPECT_THROW(CheckWritable(folder.Path() / "file" / "a.mha"), std::runtime_error);
  EXPECT_THROW(CheckWritable(""), std::runtime_error);
}

TEST(CommandLineCheckWritable, RejectsAFolderNobodyCanWriteIn)
{
  // /proc takes no new files, not even from root (how CI runs); a read-only folder, for other users.
  EXPECT_THROW(CheckWritable("/proc/uraft-write-check.mha"), std::runtime_error);
  EXPECT_THROW(AtomicOutput("/proc/uraft-write-check.mha"), std::runtime_error);
  if (::geteuid() != 0)
  {
    const ScopedTemporaryFolder folder("writable-read-only");
    fs::permissions(folder.Path(), fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(CheckWritable(folder.Path() / "a.mha"), std::runtime_error);
    fs::permissions(folder.Path(), fs::perms::owner_all);
  }
}

TEST(AtomicOutputGroup, CommitsEveryWrittenOutputOrNone)
{
  const ScopedTemporaryFolder folder("group");
  {
    uraft::AtomicOutputGroup group;
    WriteText(group.Add(folder.Path() / "a.txt").TemporaryPath(), "a");
    group.Add(folder.Path() / "unwritten.txt"); // left out: the module did not write it
    WriteText(group.Add(folder.Path() / "b.txt").TemporaryPath(), "b");
    EXPECT_FALSE(fs::exists(folder.Path() / "a.txt"));
    group.Commit();
  }
  std::vector<std::string> names;
  for (const auto & entry : fs::directory_iterator(folder.Path()))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{ "a.txt", "b.txt" }));

  // The second output cannot be moved into place (a folder with content took its name): the first, already
  // committed, is removed again, and no temporary remains.
  const ScopedTemporaryFolder failing("group-failing");
  {
    uraft::AtomicOutputGroup group;
    WriteText(group.Add(failing.Path() / "first.txt").TemporaryPath(), "1");
    WriteText(group.Add(failing.Path() / "second.txt").TemporaryPath(), "2");
    fs::create_directories(failing.Path() / "second.txt" / "occupied");
    EXPECT_THROW(group.Commit(), std::runtime_error);
  }
  fs::remove_all(failing.Path() / "second.txt");
  EXPECT_TRUE(fs::is_empty(failing.Path()));
}
