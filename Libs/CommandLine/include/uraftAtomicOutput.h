#ifndef uraftAtomicOutput_h
#define uraftAtomicOutput_h

#include <filesystem>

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
  /** Moves every file written in the temporary folder next to the target, replacing older ones. */
  void Commit();

private:
  std::filesystem::path m_Target;
  std::filesystem::path m_TemporaryFolder;
  std::filesystem::path m_TemporaryPath;
  bool m_Committed = false;
};

} // namespace uraft

#endif
