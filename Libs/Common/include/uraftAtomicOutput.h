#ifndef uraftAtomicOutput_h
#define uraftAtomicOutput_h

#include <filesystem>
#include <memory>
#include <vector>

namespace uraft
{

/** Throws std::runtime_error ("cannot write <path>: ...") unless a file can be created at `path`
 *  (its folder exists and is writable, and `path` is not a folder). Leaves nothing behind. */
void CheckWritable(const std::filesystem::path & path);

/** Writes an output under a temporary name and moves it into place only on Commit(), so an error never leaves
 *  a partial file. The temporary file lives in a hidden folder beside the target and keeps the target's file
 *  name, so writers that choose the format by extension, or write companion files (.mhd + .raw), work unchanged.
 *  Everything left uncommitted is removed by the destructor. */
class AtomicOutput
{
public:
  explicit AtomicOutput(std::filesystem::path target);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput &) = delete;
  AtomicOutput & operator=(const AtomicOutput &) = delete;

  /** Where the writer must write. */
  const std::filesystem::path & TemporaryPath() const { return m_TemporaryPath; }
  const std::filesystem::path & Target() const { return m_Target; }
  /** Whether anything was written at TemporaryPath(). */
  bool WasWritten() const;
  /** Moves every file written in the temporary folder next to the target, replacing older ones. */
  void Commit();
  /** Removes the files Commit moved into place. */
  void RemoveCommitted() noexcept;

private:
  std::filesystem::path m_Target;
  std::filesystem::path m_TemporaryFolder;
  std::filesystem::path m_TemporaryPath;
  std::vector<std::filesystem::path> m_CommittedFiles;
  bool m_Committed = false;
};

/** The outputs of one run, committed together: all of them or, should one fail, none. Outputs that were not
 *  written are left out. Everything uncommitted is removed by the destructor. */
class AtomicOutputGroup
{
public:
  /** A new output of the group; its writer writes at the returned output's TemporaryPath(). */
  AtomicOutput & Add(std::filesystem::path target);
  /** Commits every written output; if one fails, removes those committed before it and rethrows. */
  void Commit();

private:
  std::vector<std::unique_ptr<AtomicOutput>> m_Outputs;
};

} // namespace uraft

#endif
