#ifndef uraftProgressReporter_h
#define uraftProgressReporter_h

#include <chrono>
#include <iosfwd>
#include <string>

namespace uraft::cli
{

/** Reports progress on stdout in the Slicer CLI protocol (<filter-start>, <filter-progress>,
 *  <filter-stage-progress>, <filter-end>), flushed on every line. Prints filter-end when destroyed. */
class ProgressReporter
{
public:
  ProgressReporter(std::string name, std::string comment);
  ProgressReporter(std::string name, std::string comment, std::ostream & stream);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter &) = delete;
  ProgressReporter & operator=(const ProgressReporter &) = delete;

  void Progress(double fraction);      ///< overall progress in [0, 1]; repeated values are not reprinted
  void StageProgress(double fraction); ///< progress of the current stage in [0, 1]

private:
  std::string m_Name;
  std::ostream & m_Stream;
  std::chrono::steady_clock::time_point m_Start;
  int m_LastPermille = -1;
};

/** A one-line terminal progress bar with rate and ETA, for long jobs (training, long sequences); on stderr. */
class ProgressBar
{
public:
  ProgressBar(std::string label, long long total, std::ostream & stream);
  /** `done` items finished; `status` is appended (e.g. "loss 0.123"). Redraws at most ~5 times a second. */
  void Update(long long done, const std::string & status = {});
  void Finish(const std::string & status = {});

private:
  std::string Line(long long done, const std::string & status, bool finished) const;
  void Draw(const std::string & line, bool finished);

  std::string m_Label;
  long long m_Total;
  std::ostream & m_Stream;
  std::chrono::steady_clock::time_point m_Start;
  std::chrono::steady_clock::time_point m_LastDraw;
  long long m_StartDone = -1;
  long long m_Done = 0;     ///< last count given to Update, shown by Finish
  std::string m_Status;     ///< last status given to Update
  bool m_Finished = false;
};

} // namespace uraft::cli

#endif
