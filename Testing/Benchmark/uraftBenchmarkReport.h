#ifndef uraftBenchmarkReport_h
#define uraftBenchmarkReport_h

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace uraft::benchmark
{

constexpr double NotMeasured = std::numeric_limits<double>::quiet_NaN();

/** What one method achieved on one data set (or, with dataset "all", on all of them). */
struct Result
{
  std::string method;  ///< key
  std::string dataset; ///< Dataset::name, or "all"
  std::string source;  ///< "simulated", "recording", or "" for "all"
  std::string status = "ok"; ///< "ok", or why there are no numbers
  std::size_t frames = 0;    ///< registrations timed
  double endPointErrorMm = NotMeasured;
  double endPointErrorPixels = NotMeasured;
  double trueMotionMm = NotMeasured;       ///< mean ||u_true||: the error of no registration
  double residualReduction = NotMeasured;  ///< percent: 100 (1 - mean ||u_true - u_est|| / mean ||u_true||)
  double folding = NotMeasured;            ///< percent of pixels with a non-positive Jacobian determinant
  double respirationRate = NotMeasured;    ///< breaths/min from the estimated fields (sequences)
  double trueRespirationRate = NotMeasured;
  double respirationRateError = NotMeasured; ///< |estimated - true|, breaths/min
  double millisecondsPerFrame = NotMeasured;
  double framesPerSecond = NotMeasured;
  double peakMemoryMB = NotMeasured; ///< resident-memory high-water mark above the start of the registrations
  double confidenceRankCorrelation = NotMeasured; ///< ConfidenceCalibration::RankCorrelation (with --confidence)
  double confidentErrorRatio = NotMeasured;       ///< ConfidenceCalibration::ConfidentErrorRatio (with --confidence)

  /** key=value lines (for the pipe from a child process) and back. */
  std::string Serialize() const;
  static Result Deserialize(const std::string & text);
};

/** Means over the data sets of a method's results (frames-weighted time; maximum memory). */
Result Summarize(const std::string & method, const std::vector<Result> & perDataset);

/** One point of the memory curve: one forward pass of U-RAFT small. */
struct MemoryPoint
{
  int size = 0;                ///< frame side, pixels
  std::string mode;            ///< correlation mode
  std::string status = "ok";
  double peakMemoryMB = NotMeasured;
  double milliseconds = NotMeasured;
  double correlationEstimateMB = NotMeasured; ///< FlowEstimator::CorrelationMemoryBytes

  std::string Serialize() const;
  static MemoryPoint Deserialize(const std::string & text);
};

struct ReportContext
{
  std::vector<std::string> settings;     ///< lines describing the run
  std::vector<std::string> datasets;     ///< one line per data set
  std::map<std::string, std::string> notes; ///< method key -> note (not available, model used)
  std::string memoryCurveModel;          ///< which network the memory curve measured
};

void WriteCSV(const std::vector<Result> & results, const std::filesystem::path & path);
void WriteMemoryCSV(const std::vector<MemoryPoint> & points, const std::filesystem::path & path);
/** The Markdown report (also what is printed). */
std::string MarkdownReport(const std::vector<Result> & results, const std::vector<MemoryPoint> & memory,
                           const ReportContext & context);
/** Accuracy (mean EPE, pixels) against time per frame (log scale), one marker per method, drawn with OpenCV. */
void WriteAccuracyTimePlot(const std::vector<Result> & summaries, const std::filesystem::path & path);

} // namespace uraft::benchmark

#endif
