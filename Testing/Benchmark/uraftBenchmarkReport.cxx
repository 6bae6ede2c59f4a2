#include "uraftBenchmarkReport.h"

#include "uraftBenchmarkMethods.h"
#include "uraftChart.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace uraft::benchmark
{
namespace
{

std::string
Number(double value, int decimals)
{
  if (!std::isfinite(value))
  {
    return "";
  }
  std::ostringstream text;
  text << std::fixed << std::setprecision(decimals) << value;
  return text.str();
}

/** Markdown cell: the number, or a dash when not measured. */
std::string
Cell(double value, int decimals)
{
  const auto text = Number(value, decimals);
  return text.empty() ? "–" : text;
}

double
ParseNumber(const std::string & text)
{
  if (text.empty() || text == "nan")
  {
    return NotMeasured;
  }
  return std::stod(text);
}

std::string
Serialized(double value)
{
  if (!std::isfinite(value))
  {
    return "nan";
  }
  std::ostringstream text;
  text << std::setprecision(10) << value;
  return text.str();
}

std::map<std::string, std::string>
ParseLines(const std::string & text)
{
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line))
  {
    const auto equals = line.find('=');
    if (equals != std::string::npos)
    {
      values[line.substr(0, equals)] = line.substr(equals + 1);
    }
  }
  return values;
}

std::string
OneLine(std::string text)
{
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

double
MeanOf(const std::vector<Result> & results, double Result::*member)
{
  double sum = 0.0;
  int count = 0;
  for (const auto & result : results)
  {
    if (std::isfinite(result.*member))
    {
      sum += result.*member;
      ++count;
    }
  }
  return count > 0 ? sum / count : NotMeasured;
}

std::string
CSVField(const std::string & text)
{
  if (text.find_first_of(",\"\n") == std::string::npos)
  {
    return text;
  }
  std::string quoted = "\"";
  for (char c : text)
  {
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return quoted + "\"";
}

void
WriteText(const std::string & text, const std::filesystem::path & path)
{
  std::ofstream file(path);
  file << text;
  if (!file)
  {
    throw std::runtime_error("cannot write " + path.string());
  }
}

} // namespace

std::string
Result::Serialize() const
{
  std::ostringstream text;
  text << "method=" << method << "\ndataset=" << dataset << "\nsource=" << source << "\nstatus=" << OneLine(status)
       << "\nframes=" << frames << "\nendPointErrorMm=" << Serialized(endPointErrorMm)
       << "\nendPointErrorPixels=" << Serialized(endPointErrorPixels) << "\ntrueMotionMm=" << Serialized(trueMotionMm)
       << "\nresidualReduction=" << Serialized(residualReduction) << "\nfolding=" << Serialized(folding)
       << "\nrespirationRate=" << Serialized(respirationRate)
       << "\ntrueRespirationRate=" << Serialized(trueRespirationRate)
       << "\nrespirationRateError=" << Serialized(respirationRateError)
       << "\nmillisecondsPerFrame=" << Serialized(millisecondsPerFrame)
       << "\nframesPerSecond=" << Serialized(framesPerSecond) << "\npeakMemoryMB=" << Serialized(peakMemoryMB)
       << "\nconfidenceRankCorrelation=" << Serialized(confidenceRankCorrelation)
       << "\nconfidentErrorRatio=" << Serialized(confidentErrorRatio) << "\n";
  return text.str();
}

Result
Result::Deserialize(const std::string & text)
{
  auto values = ParseLines(text);
  Result result;
  result.method = values["method"];
  result.dataset = values["dataset"];
  result.source = values["source"];
  result.status = values.count("status") ? values["status"] : "failed: no result";
  result.frames = values["frames"].empty() ? 0 : std::stoul(values["frames"]);
  result.endPointErrorMm = ParseNumber(values["endPointErrorMm"]);
  result.endPointErrorPixels = ParseNumber(values["endPointErrorPixels"]);
  result.trueMotionMm = ParseNumber(values["trueMotionMm"]);
  result.residualReduction = ParseNumber(values["residualReduction"]);
  result.folding = ParseNumber(values["folding"]);
  result.respirationRate = ParseNumber(values["respirationRate"]);
  result.trueRespirationRate = ParseNumber(values["trueRespirationRate"]);
  result.respirationRateError = ParseNumber(values["respirationRateError"]);
  result.millisecondsPerFrame = ParseNumber(values["millisecondsPerFrame"]);
  result.framesPerSecond = ParseNumber(values["framesPerSecond"]);
  result.peakMemoryMB = ParseNumber(values["peakMemoryMB"]);
  result.confidenceRankCorrelation = ParseNumber(values["confidenceRankCorrelation"]);
  result.confidentErrorRatio = ParseNumber(values["confidentErrorRatio"]);
  return result;
}

std::string
MemoryPoint::Serialize() const
{
  std::ostringstream text;
  text << "size=" << size << "\nmode=" << mode << "\nstatus=" << OneLine(status)
       << "\npeakMemoryMB=" << Serialized(peakMemoryMB) << "\nmilliseconds=" << Serialized(milliseconds)
       << "\ncorrelationEstimateMB=" << Serialized(correlationEstimateMB) << "\n";
  return text.str();
}

MemoryPoint
MemoryPoint::Deserialize(const std::string & text)
{
  auto values = ParseLines(text);
  MemoryPoint point;
  point.size = values["size"].empty() ? 0 : std::stoi(values["size"]);
  point.mode = values["mode"];
  point.status = values.count("status") ? values["status"] : "failed: no result";
  point.peakMemoryMB = ParseNumber(values["peakMemoryMB"]);
  point.milliseconds = ParseNumber(values["milliseconds"]);
  point.correlationEstimateMB = ParseNumber(values["correlationEstimateMB"]);
  return point;
}

Result
Summarize(const std::string & method, const std::vector<Result> & perDataset)
{
  Result summary;
  summary.method = method;
  summary.dataset = "all";
  std::vector<Result> measured;
  for (const auto & result : perDataset)
  {
    if (result.method == method && result.dataset != "all")
    {
      if (result.status == "ok")
      {
        measured.push_back(result);
      }
      else if (summary.status == "ok")
      {
        summary.status = result.status; // the first problem, when nothing was measured
      }
    }
  }
  if (measured.empty())
  {
    if (summary.status == "ok")
    {
      summary.status = "no data";
    }
    return summary;
  }
  summary.status = "ok";
  // Millimetres only where the spacing is calibrated: the simulations (recordings carry their files' units).
  std::vector<Result> simulated;
  std::copy_if(measured.begin(), measured.end(), std::back_inserter(simulated),
               [](const Result & r) { return r.source == "simulated"; });
  summary.endPointErrorMm = MeanOf(simulated.empty() ? measured : simulated, &Result::endPointErrorMm);
  summary.endPointErrorPixels = MeanOf(measured, &Result::endPointErrorPixels);
  summary.trueMotionMm = MeanOf(measured, &Result::trueMotionMm);
  summary.residualReduction = MeanOf(measured, &Result::residualReduction);
  summary.folding = MeanOf(measured, &Result::folding);
  summary.respirationRateError = MeanOf(measured, &Result::respirationRateError);
  summary.confidenceRankCorrelation = MeanOf(measured, &Result::confidenceRankCorrelation);
  summary.confidentErrorRatio = MeanOf(measured, &Result::confidentErrorRatio);
  double milliseconds = 0.0;
  for (const auto & result : measured)
  {
    summary.frames += result.frames;
    milliseconds += result.millisecondsPerFrame * static_cast<double>(result.frames);
    if (std::isfinite(result.peakMemoryMB))
    {
      summary.peakMemoryMB = std::isfinite(summary.peakMemoryMB) ? std::max(summary.peakMemoryMB, result.peakMemoryMB)
                                                                 : result.peakMemoryMB;
    }
  }
  if (summary.frames > 0)
  {
    summary.millisecondsPerFrame = milliseconds / static_cast<double>(summary.frames);
    summary.framesPerSecond = 1000.0 / summary.millisecondsPerFrame;
  }
  return summary;
}

void
WriteCSV(const std::vector<Result> & results, const std::filesystem::path & path)
{
  std::ostringstream csv;
  csv << "method,label,dataset,source,status,frames,epe_mm,epe_px,true_motion_mm,residual_reduction_percent,"
         "folding_percent,respiration_rate_bpm,true_respiration_rate_bpm,respiration_rate_error_bpm,ms_per_frame,"
         "frames_per_second,peak_memory_mb,confidence_rank_correlation,confident_error_ratio\n";
  for (const auto & r : results)
  {
    csv << r.method << ',' << CSVField(MethodLabel(r.method)) << ',' << CSVField(r.dataset) << ',' << r.source << ','
        << CSVField(r.status) << ',' << r.frames << ',' << Number(r.endPointErrorMm, 4) << ','
        << Number(r.endPointErrorPixels, 3) << ',' << Number(r.trueMotionMm, 4) << ','
        << Number(r.residualReduction, 2) << ',' << Number(r.folding, 3) << ',' << Number(r.respirationRate, 2) << ','
        << Number(r.trueRespirationRate, 2) << ',' << Number(r.respirationRateError, 2) << ','
        << Number(r.millisecondsPerFrame, 2) << ',' << Number(r.framesPerSecond, 2) << ','
        << Number(r.peakMemoryMB, 1) << ',' << Number(r.confidenceRankCorrelation, 3) << ','
        << Number(r.confidentErrorRatio, 3) << '\n';
  }
  WriteText(csv.str(), path);
}

void
WriteMemoryCSV(const std::vector<MemoryPoint> & points, const std::filesystem::path & path)
{
  std::ostringstream csv;
  csv << "size_px,correlation_mode,status,peak_memory_mb,ms_per_forward,correlation_estimate_mb\n";
  for (const auto & p : points)
  {
    csv << p.size << ',' << p.mode << ',' << CSVField(p.status) << ',' << Number(p.peakMemoryMB, 1) << ','
        << Number(p.milliseconds, 1) << ',' << Number(p.correlationEstimateMB, 1) << '\n';
  }
  WriteText(csv.str(), path);
}

std::string
MarkdownReport(const std::vector<Result> & results, const std::vector<MemoryPoint> & memory,
               const ReportContext & context)
{
  std::ostringstream md;
  md << "# U-RAFT benchmark\n\n";
  for (const auto & line : context.settings)
  {
    md << "- " << line << "\n";
  }
  md << "\n## Data\n\n";
  for (const auto & line : context.datasets)
  {
    md << "- " << line << "\n";
  }

  auto table = [&](const std::string & dataset, bool withRate) {
    md << "| Method | EPE (mm) | EPE (px) | Residual-motion reduction (%) | Folding (%) |"
       << (withRate ? " Rate (bpm) | Rate error (bpm) |" : "") << " ms/frame | frames/s | Peak memory (MB) | Status |\n";
    md << "|---|---:|---:|---:|---:|" << (withRate ? "---:|---:|" : "") << "---:|---:|---:|---|\n";
    for (const auto & r : results)
    {
      if (r.dataset != dataset)
      {
        continue;
      }
      md << "| " << MethodLabel(r.method) << " | " << Cell(r.endPointErrorMm, 3) << " | "
         << Cell(r.endPointErrorPixels, 2) << " | " << Cell(r.residualReduction, 1) << " | " << Cell(r.folding, 2)
         << " | ";
      if (withRate)
      {
        md << Cell(dataset == "all" ? NotMeasured : r.respirationRate, 1) << " | " << Cell(r.respirationRateError, 1)
           << " | ";
      }
      md << Cell(r.millisecondsPerFrame, 1) << " | " << Cell(r.framesPerSecond, 1) << " | "
         << Cell(r.peakMemoryMB, 0) << " | " << r.status << " |\n";
    }
    md << "\n";
  };

  md << "\n## Summary (mean over the data sets; EPE in mm over the simulated ones)\n\n";
  table("all", true);

  std::vector<std::pair<std::string, std::string>> datasets; // name, source, in order of appearance
  for (const auto & r : results)
  {
    if (r.dataset != "all" && r.status == "ok" &&
        std::none_of(datasets.begin(), datasets.end(), [&](const auto & d) { return d.first == r.dataset; }))
    {
      datasets.emplace_back(r.dataset, r.source);
    }
  }
  for (const auto & [name, source] : datasets)
  {
    double trueMotion = NotMeasured, trueRate = NotMeasured;
    for (const auto & r : results)
    {
      if (r.dataset == name && r.status == "ok")
      {
        trueMotion = r.trueMotionMm;
        trueRate = r.trueRespirationRate;
        break;
      }
    }
    md << "## " << name << " (" << source << ")\n\nMean true motion " << Cell(trueMotion, 3) << " mm";
    if (std::isfinite(trueRate))
    {
      md << "; true respiration rate " << Cell(trueRate, 2) << " breaths/min";
    }
    md << ".\n\n";
    table(name, source == "simulated");
  }

  if (std::any_of(results.begin(), results.end(), [](const Result & r) { return std::isfinite(r.confidenceRankCorrelation); }))
  {
    md << "## Confidence calibration\n\n"
       << "Spearman's rho of (1 - confidence) and the true end-point error per pixel, and the mean error of the more "
          "confident half of the pixels over that of the rest.\n\n";
    md << "| Method | Data set | rho | confident / rest error |\n|---|---|---:|---:|\n";
    for (const auto & r : results)
    {
      if (std::isfinite(r.confidenceRankCorrelation))
      {
        md << "| " << MethodLabel(r.method) << " | " << r.dataset << " | " << Cell(r.confidenceRankCorrelation, 2)
           << " | " << Cell(r.confidentErrorRatio, 2) << " |\n";
      }
    }
    md << "\n";
  }

  if (!memory.empty())
  {
    md << "## Memory curve of U-RAFT small (one forward pass)\n\n" << context.memoryCurveModel << "\n\n";
    md << "| Frame (px) | Correlation | Peak memory (MB) | Time (ms) | Correlation estimate (MB) | Status |\n";
    md << "|---:|---|---:|---:|---:|---|\n";
    for (const auto & p : memory)
    {
      md << "| " << p.size << "x" << p.size << " | " << p.mode << " | " << Cell(p.peakMemoryMB, 0) << " | "
         << Cell(p.milliseconds, 0) << " | " << Cell(p.correlationEstimateMB, 2) << " | " << p.status << " |\n";
    }
    md << "\n";
  }

  if (!context.notes.empty())
  {
    md << "## Methods\n\n";
    for (const auto & method : KnownMethods())
    {
      if (auto note = context.notes.find(method.key); note != context.notes.end())
      {
        md << "- " << method.label << ": " << note->second << "\n";
      }
    }
    md << "\n";
  }
  md << "## Definitions\n\n"
     << "- EPE: mean over the evaluated pixels (all but a border of 1/16 of the side) of ||u_est - u_true||, in mm "
        "and in pixels, averaged over the frames. The recordings' spacing is that of their files (uncalibrated "
        "PLUS video: 1 unit per original pixel), so the summary's mm average only the simulated sequences; the "
        "pixels compare across all data sets.\n"
     << "- Residual-motion reduction: 100 (1 - mean ||u_true - u_est|| / mean ||u_true||); 0 is no registration, "
        "100 is perfect.\n"
     << "- Folding: percentage of pixels where the Jacobian determinant of x -> x + u(x) is not positive.\n"
     << "- Respiration rate (simulated sequences): FFT peak, refined by interpolation, of the spatial-mean axial "
        "displacement over time; error against the simulation's true rate.\n"
     << "- Time: wall-clock registration time per frame (the metrics excluded, one untimed warm-up registration "
        "first); U-RAFT encodes a sequence's reference once and starts each frame from the previous field.\n"
     << "- Peak memory: resident-memory high-water mark (VmHWM) of the run's own process above its resident size "
        "before the first registration (the data and the loaded model are not counted).\n";
  return md.str();
}

void
WriteAccuracyTimePlot(const std::vector<Result> & summaries, const std::filesystem::path & path)
{
  std::vector<const Result *> points;
  for (const auto & r : summaries)
  {
    if (r.status == "ok" && std::isfinite(r.millisecondsPerFrame) && r.millisecondsPerFrame > 0.0 &&
        std::isfinite(r.endPointErrorPixels))
    {
      points.push_back(&r);
    }
  }
  // Time on a log scale spanning whole decades, with a sixth of a decade of margin that keeps the marks off the frame.
  double tMin = 1.0, tMax = 1000.0, eMax = 1.0;
  if (!points.empty())
  {
    tMin = 1e300;
    tMax = 0.0;
    eMax = 0.0;
    for (const auto * p : points)
    {
      tMin = std::min(tMin, p->millisecondsPerFrame);
      tMax = std::max(tMax, p->millisecondsPerFrame);
      eMax = std::max(eMax, p->endPointErrorPixels);
    }
  }
  const double decadeLow = std::floor(std::log10(tMin) - 0.17);
  const double decadeHigh = std::max(decadeLow + 1.0, std::ceil(std::log10(tMax) + 0.17));
  using namespace plot;
  Chart chart("Accuracy versus time per frame",
              { "time per frame (ms, log scale)", std::pow(10.0, decadeLow), std::pow(10.0, decadeHigh), true },
              { "mean end-point error (px)", 0.0, 1.1 * eMax }, { { 900, 620 }, 260 });
  const std::vector<cv::Scalar> colours{ Red, Orange, Green, { 30, 110, 30 }, { 140, 200, 90 }, Blue, Purple, Gray };
  const std::vector<int> markers{ cv::MARKER_DIAMOND, cv::MARKER_DIAMOND,     cv::MARKER_SQUARE,
                                  cv::MARKER_SQUARE,  cv::MARKER_SQUARE,      cv::MARKER_TRIANGLE_UP,
                                  cv::MARKER_TRIANGLE_DOWN, cv::MARKER_STAR };
  for (const auto * p : points)
  {
    const auto & known = KnownMethods();
    const auto index = static_cast<std::size_t>(
      std::find_if(known.begin(), known.end(), [&](const MethodName & m) { return m.key == p->method; }) -
      known.begin());
    chart.Points({ p->millisecondsPerFrame }, { p->endPointErrorPixels }, colours[index % colours.size()],
                 MethodLabel(p->method), markers[index % markers.size()]);
  }
  if (points.empty())
  {
    chart.Message("no method measured");
  }
  WritePNG(chart.Finish(), path);
}

} // namespace uraft::benchmark
