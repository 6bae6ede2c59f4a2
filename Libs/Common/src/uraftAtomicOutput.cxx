#include "uraftAtomicOutput.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace uraft
{
namespace fs = std::filesystem;

namespace
{

// Distinguishes the temporary names of one process.
unsigned NextCounter()
{
  static std::atomic<unsigned> counter{ 0 };
  return counter++;
}

fs::path FolderOf(const fs::path & path)
{
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

[[noreturn]] void CannotWrite(const fs::path & path, const std::string & reason)
{
  throw std::runtime_error("cannot write " + path.string() + ": " + reason);
}

void CheckTarget(const fs::path & path)
{
  if (path.empty())
  {
    throw std::runtime_error("cannot write an empty path");
  }
  std::error_code error;
  if (fs::is_directory(path, error))
  {
    CannotWrite(path, "it is a folder");
  }
  if (!path.has_filename())
  {
    CannotWrite(path, "it names a folder, not a file");
  }
  const fs::path folder = FolderOf(path);
  if (!fs::exists(folder, error))
  {
    CannotWrite(path, "folder " + folder.string() + " does not exist");
  }
  if (!fs::is_directory(folder, error))
  {
    CannotWrite(path, folder.string() + " is not a folder");
  }
}

} // namespace

void CheckWritable(const fs::path & path)
{
  CheckTarget(path);
  // Creating a file is the only reliable test (permissions, read-only mounts, ACLs); it is removed at once.
  const fs::path probe = FolderOf(path) / ("." + path.filename().string() + ".write-check-" +
                                           std::to_string(::getpid()) + "-" + std::to_string(NextCounter()));
  const int descriptor = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (descriptor < 0)
  {
    CannotWrite(path, std::strerror(errno));
  }
  ::close(descriptor);
  std::error_code ignored;
  fs::remove(probe, ignored);
}

AtomicOutput::AtomicOutput(fs::path target)
  : m_Target(std::move(target))
{
  CheckTarget(m_Target);
  const fs::path folder = FolderOf(m_Target);
  const std::string prefix = "." + m_Target.filename().string() + ".partial-" + std::to_string(::getpid()) + "-";
  while (true)
  {
    m_TemporaryFolder = folder / (prefix + std::to_string(NextCounter()));
    std::error_code error;
    if (fs::create_directory(m_TemporaryFolder, error))
    {
      break;
    }
    if (error)
    {
      CannotWrite(m_Target, error.message());
    }
    // The name is left over from an earlier process with the same id: try the next one.
  }
  m_TemporaryPath = m_TemporaryFolder / m_Target.filename();
}

AtomicOutput::~AtomicOutput()
{
  std::error_code ignored;
  fs::remove_all(m_TemporaryFolder, ignored);
}

void AtomicOutput::Commit()
{
  if (m_Committed)
  {
    return;
  }
  std::error_code error;
  if (!fs::exists(m_TemporaryPath, error))
  {
    CannotWrite(m_Target, "nothing was written to the temporary file");
  }
  // Companion files (.raw of a .mhd) first, the target last: whoever sees the target sees a complete output.
  const fs::path folder = FolderOf(m_Target);
  const auto move = [&](const fs::path & from) {
    fs::rename(from, folder / from.filename(), error);
    if (error)
    {
      CannotWrite(folder / from.filename(), error.message());
    }
    m_CommittedFiles.push_back(folder / from.filename());
  };
  std::vector<fs::path> companions;
  for (const fs::directory_entry & entry : fs::directory_iterator(m_TemporaryFolder))
  {
    if (entry.path().filename() != m_Target.filename())
    {
      companions.push_back(entry.path());
    }
  }
  for (const fs::path & companion : companions)
  {
    move(companion);
  }
  move(m_TemporaryPath);
  m_Committed = true;
  fs::remove(m_TemporaryFolder, error);
}

bool AtomicOutput::WasWritten() const
{
  std::error_code ignored;
  return fs::exists(m_TemporaryPath, ignored);
}

void AtomicOutput::RemoveCommitted() noexcept
{
  for (const fs::path & file : m_CommittedFiles)
  {
    std::error_code ignored;
    fs::remove(file, ignored);
  }
  m_CommittedFiles.clear();
}

AtomicOutput & AtomicOutputGroup::Add(fs::path target)
{
  m_Outputs.push_back(std::make_unique<AtomicOutput>(std::move(target)));
  return *m_Outputs.back();
}

void AtomicOutputGroup::Commit()
{
  try
  {
    for (const auto & output : m_Outputs)
    {
      if (output->WasWritten())
      {
        output->Commit();
      }
    }
  }
  catch (...)
  {
    for (const auto & output : m_Outputs)
    {
      output->RemoveCommitted(); // also the part of a failed Commit that was moved
    }
    throw;
  }
}

} // namespace uraft
