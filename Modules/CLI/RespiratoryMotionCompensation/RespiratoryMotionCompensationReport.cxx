// The report's charts (uraft::plot) and image panels.

#include "RespiratoryMotionCompensationReport.h"

#include "uraftChart.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace uraft::report
{
namespace
{

using namespace uraft::plot;

double Maximum(const std::vector<double> & a, const std::vector<double> & b = {})
{
  double m = 0.0;
  for (const auto * values : { &a, &b })
  {
    for (const double v : *values)
    {
      if (std::isfinite(v))
      {
        m = std::max(m, v);
      }
    }
  }
  return m;
}

std::vector<double> RelativeTimes(const std::vector<double> & timestamps)
{
  std::vector<double> t(timestamps);
  for (double & value : t)
  {
    value -= timestamps.empty() ? 0.0 : timestamps.front();
  }
  return t;
}

cv::Mat TimePlot(const std::string & title, const std::vector<double> & times, const std::vector<double> & before,
                 const std::vector<double> & after)
{
  // Headroom above the curves for the two-entry legend in the top right corner.
  const double top = std::max(1e-3, 1.3 * Maximum(before, after));
  Chart chart(title, { "time (s)", 0.0, times.empty() ? 1.0 : std::max(times.back(), 1e-3) },
              { "displacement (mm)", 0.0, top });
  chart.Line(times, before, Orange, "before compensation");
  if (!after.empty())
  {
    chart.Line(times, after, Blue, "after compensation (residual)");
  }
  return chart.Finish();
}

cv::Mat SpectrumPlot(const CompensationMeasures & result, const CompensationParameters & parameters)
{
  const Spectrum & spectrum = result.spectrum;
  const double nyquist = 30.0 * result.frameRate; // breaths/min
  const double right = std::min(nyquist, std::max(1.5 * parameters.spectrum.maximumRate, 10.0));
  std::vector<double> rates;
  std::vector<double> amplitudes;
  for (std::size_t k = 0; k < spectrum.frequency.size(); ++k)
  {
    if (60.0 * spectrum.frequency[k] <= right)
    {
      rates.push_back(60.0 * spectrum.frequency[k]);
      amplitudes.push_back(spectrum.amplitude[k]);
    }
  }
  Chart chart("Spectrum of the respiratory signal", { "rate (breaths/min)", 0.0, right },
              { "amplitude (mm)", 0.0, std::max(1e-4, 1.1 * Maximum(amplitudes)) });
  chart.Band(60.0 * spectrum.bandLow, 60.0 * spectrum.bandHigh, BandColour);
  chart.Line(rates, amplitudes, Blue, "amplitude");
  if (spectrum.peakFound)
  {
    chart.VerticalLine(60.0 * spectrum.peakFrequency, Red,
                       "peak " + Number(60.0 * spectrum.peakFrequency, 1) + " breaths/min");
    chart.Ring(60.0 * spectrum.peakFrequency, spectrum.peakAmplitude, Red);
  }
  return chart.Finish();
}

/** Display size of a grid at `pixels` for its larger physical side, keeping the physical aspect ratio. */
cv::Size DisplaySize(const ImageType * image, int pixels)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const double width = size[0] * image->GetSpacing()[0];
  const double height = size[1] * image->GetSpacing()[1];
  const double scale = pixels / std::max(width, height);
  return { std::max(1, static_cast<int>(std::lround(width * scale))),
           std::max(1, static_cast<int>(std::lround(height * scale))) };
}

cv::Mat ToGray(const ImageType * image, double low, double high)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  cv::Mat gray(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_8UC1);
  const float * buffer = image->GetBufferPointer();
  const double scale = high > low ? 255.0 / (high - low) : 1.0;
  for (int y = 0; y < gray.rows; ++y)
  {
    for (int x = 0; x < gray.cols; ++x)
    {
      gray.at<unsigned char>(y, x) =
        cv::saturate_cast<unsigned char>((buffer[static_cast<std::size_t>(y) * size[0] + x] - low) * scale);
    }
  }
  return gray;
}

std::pair<double, double> Window(const ImageType * image)
{
  std::vector<float> values(image->GetBufferPointer(),
                            image->GetBufferPointer() + image->GetLargestPossibleRegion().GetNumberOfPixels());
  std::sort(values.begin(), values.end());
  const double low = values[static_cast<std::size_t>(0.01 * (values.size() - 1))];
  const double high = values[static_cast<std::size_t>(0.995 * (values.size() - 1))];
  return { low, high > low ? high : low + 1.0 };
}

ImageType::Pointer AbsoluteDifference(const ImageType * a, const ImageType * b)
{
  auto difference = ImageType::New();
  difference->CopyInformation(a);
  difference->SetRegions(a->GetLargestPossibleRegion());
  difference->Allocate();
  const std::size_t n = a->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    difference->GetBufferPointer()[i] = std::abs(a->GetBufferPointer()[i] - b->GetBufferPointer()[i]);
  }
  return difference;
}

void Place(cv::Mat & canvas, const cv::Mat & tile, cv::Point corner, const std::string & title)
{
  cv::Mat color;
  if (tile.channels() == 1)
  {
    cv::cvtColor(tile, color, cv::COLOR_GRAY2BGR);
  }
  else
  {
    color = tile;
  }
  color.copyTo(canvas(cv::Rect(corner.x, corner.y, color.cols, color.rows)));
  cv::rectangle(canvas, cv::Rect(corner.x - 1, corner.y - 1, color.cols + 2, color.rows + 2), Gray, 1);
  Text(canvas, title, { corner.x, corner.y - 10 }, 0.55, Black, 1);
}

/** A gray tile tinted red where the confidence (resized to the tile) is low: 0 is full red, 1 leaves the gray. */
cv::Mat ConfidenceOverlay(const cv::Mat & gray, const ImageType * confidence)
{
  cv::Mat color;
  cv::cvtColor(gray, color, cv::COLOR_GRAY2BGR);
  cv::Mat map = ToGray(confidence, 0.0, 1.0);
  cv::resize(map, map, gray.size(), 0.0, 0.0, cv::INTER_LINEAR);
  for (int y = 0; y < color.rows; ++y)
  {
    for (int x = 0; x < color.cols; ++x)
    {
      const double doubt = 0.7 * (1.0 - map.at<unsigned char>(y, x) / 255.0);
      auto & pixel = color.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)
      {
        pixel[c] = cv::saturate_cast<unsigned char>((1.0 - doubt) * pixel[c] + doubt * Red[c]);
      }
    }
  }
  return color;
}

cv::Mat FramesPanel(const CompensationMeasures & result, const CompensationParameters & parameters)
{
  const std::size_t ref = parameters.referenceFrame;
  const LargestMotionFrame & shown = result.largestMotion;
  const std::size_t frame = shown.index;
  const ImageType * reference = shown.reference;
  const ImageType * original = shown.original;
  const ImageType * compensated = shown.compensated;
  const auto [low, high] = Window(reference);
  const cv::Size tile = DisplaySize(reference, 320);
  auto show = [&](const ImageType * image, double lo, double hi) {
    cv::Mat resized;
    cv::resize(ToGray(image, lo, hi), resized, tile, 0.0, 0.0, cv::INTER_LINEAR);
    return resized;
  };
  const int gap = 40;
  const int left = 30;
  cv::Mat canvas(2 * tile.height + 3 * gap + 40, 3 * tile.width + 2 * gap + 2 * left, CV_8UC3, White);
  Text(canvas, "Reference, original and compensated frames", { left, 28 }, 0.7, Black, 2);
  const int top = 40 + gap;
  Place(canvas, show(reference, low, high), { left, top }, "reference (frame " + std::to_string(ref) + ")");
  Place(canvas, show(original, low, high), { left + tile.width + gap, top },
        "original (frame " + std::to_string(frame) + ")");
  if (!shown.confidence)
  {
    Place(canvas, show(compensated, low, high), { left + 2 * (tile.width + gap), top },
          "compensated (frame " + std::to_string(frame) + ")");
  }
  else
  {
    Place(canvas, ConfidenceOverlay(show(compensated, low, high), shown.confidence),
          { left + 2 * (tile.width + gap), top }, "compensated (frame " + std::to_string(frame) + "), red: doubt");
  }
  const auto before = AbsoluteDifference(original, reference);
  const auto after = AbsoluteDifference(compensated, reference);
  const double differenceTop = 0.5 * (high - low);
  const int second = top + tile.height + gap;
  Place(canvas, show(before, 0.0, differenceTop), { left + tile.width + gap, second }, "|original - reference|");
  Place(canvas, show(after, 0.0, differenceTop), { left + 2 * (tile.width + gap), second },
        "|compensated - reference|");

  // The tracked point on the three frames.
  itk::ContinuousIndex<double, 2> index;
  reference->TransformPhysicalPointToContinuousIndex(result.trackPoint, index);
  const auto size = reference->GetLargestPossibleRegion().GetSize();
  const cv::Point mark(static_cast<int>(std::lround((index[0] + 0.5) / size[0] * tile.width)),
                       static_cast<int>(std::lround((index[1] + 0.5) / size[1] * tile.height)));
  for (int k = 0; k < 3; ++k)
  {
    const cv::Point centre(left + k * (tile.width + gap) + mark.x, top + mark.y);
    cv::drawMarker(canvas, centre, Red, cv::MARKER_CROSS, 14, 2, cv::LINE_AA);
  }

  // The summary in the free corner.
  int y = second + 10;
  const auto line = [&](const std::string & text) {
    Text(canvas, text, { left, y }, 0.5);
    y += 24;
  };
  line("method: " + RegistrationMethodLabel(parameters.method));
  line("frames: " + std::to_string(result.timestamps.size()) + " at " + Number(result.frameRate, 2) + " /s");
  line("mean displacement before: " + Number(result.reduction.before, 3) + " mm");
  if (!result.meanDisplacementAfter.empty())
  {
    line("mean displacement after: " + Number(result.reduction.after, 3) + " mm");
    line("reduction: " + Number(result.reduction.reductionPercent, 1) + " %");
  }
  line("respiration rate: " + (result.spectrum.peakFound ? Number(result.respirationRate, 2) + " breaths/min"
                                                         : std::string("not measurable")));
  if (!result.meanConfidence.empty())
  {
    line("mean confidence: " + Number(MeanOverFrames(result.meanConfidence, ref), 3));
  }
  line("tracked point (red): " + Number(result.trackPoint[0], 1) + ", " + Number(result.trackPoint[1], 1) + " mm");
  return canvas;
}

cv::Mat FrequencyMap(const CompensationMeasures & result, const CompensationParameters & parameters)
{
  const ImageType * map = result.dominantFrequencyMap;
  const double low = parameters.spectrum.minimumRate;
  const double high = std::max(low + 1e-3, std::min(parameters.spectrum.maximumRate, 60.0 * result.spectrum.bandHigh));
  const auto size = map->GetLargestPossibleRegion().GetSize();
  cv::Mat scaled(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_8UC1);
  cv::Mat missing(scaled.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < scaled.rows; ++y)
  {
    for (int x = 0; x < scaled.cols; ++x)
    {
      const double rate = 60.0 * map->GetBufferPointer()[static_cast<std::size_t>(y) * size[0] + x];
      scaled.at<unsigned char>(y, x) = cv::saturate_cast<unsigned char>(255.0 * (rate - low) / (high - low));
      missing.at<unsigned char>(y, x) = rate > 0.0 ? 0 : 255;
    }
  }
  cv::Mat colored;
  cv::applyColorMap(scaled, colored, cv::COLORMAP_VIRIDIS);
  colored.setTo(cv::Scalar(60, 60, 60), missing);
  const cv::Size tile = DisplaySize(map, 420);
  cv::resize(colored, colored, tile, 0.0, 0.0, cv::INTER_NEAREST);

  const int left = 40;
  const int top = 80;
  cv::Mat canvas(tile.height + top + 50, tile.width + left + 170, CV_8UC3, White);
  Text(canvas, "Dominant frequency of the motion", { left, 30 }, 0.7, Black, 2);
  Text(canvas, "respiration rate " +
                 (result.spectrum.peakFound ? Number(result.respirationRate, 2) + " breaths/min" : std::string("n/a")) +
                 "; gray: no motion",
       { left, 58 }, 0.5);
  colored.copyTo(canvas(cv::Rect(left, top, tile.width, tile.height)));
  cv::rectangle(canvas, cv::Rect(left - 1, top - 1, tile.width + 2, tile.height + 2), Gray, 1);

  // Colour bar with its scale in breaths per minute.
  const int barX = left + tile.width + 30;
  const int barWidth = 24;
  cv::Mat ramp(tile.height, 1, CV_8UC1);
  for (int y = 0; y < tile.height; ++y)
  {
    ramp.at<unsigned char>(y, 0) = cv::saturate_cast<unsigned char>(255.0 * (tile.height - 1 - y) / std::max(1, tile.height - 1));
  }
  cv::Mat bar;
  cv::applyColorMap(ramp, bar, cv::COLORMAP_VIRIDIS);
  cv::resize(bar, bar, { barWidth, tile.height }, 0.0, 0.0, cv::INTER_NEAREST);
  bar.copyTo(canvas(cv::Rect(barX, top, barWidth, tile.height)));
  cv::rectangle(canvas, cv::Rect(barX - 1, top - 1, barWidth + 2, tile.height + 2), Gray, 1);
  const Ticks ticks = RoundTicks(low, high, 6);
  for (const double rate : ticks.values)
  {
    const int y = top + static_cast<int>(std::lround((high - rate) / (high - low) * (tile.height - 1)));
    cv::line(canvas, { barX + barWidth, y }, { barX + barWidth + 6, y }, Black, 1);
    Text(canvas, Number(rate, ticks.decimals), { barX + barWidth + 10, y + 5 }, 0.45);
  }
  Text(canvas, "breaths/min", { barX - 10, top + tile.height + 30 }, 0.45);
  return canvas;
}

} // namespace

std::vector<std::string> ReportFileNames()
{
  return { "tracked_point_displacement.png", "mean_displacement.png", "spectrum.png", "dominant_frequency_map.png",
           "frames.png" };
}

void WriteReport(const CompensationMeasures & result,
                 const CompensationParameters & parameters, const std::filesystem::path & folder)
{
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder))
  {
    throw std::runtime_error("cannot create the report folder " + folder.string());
  }
  const auto names = ReportFileNames();
  const std::vector<double> times = RelativeTimes(result.timestamps);
  std::ostringstream point;
  point << std::fixed << std::setprecision(1) << "(" << result.trackPoint[0] << ", " << result.trackPoint[1] << ") mm";
  WritePNG(TimePlot("Displacement of the tracked point " + point.str(), times, result.trackedBefore, result.trackedAfter),
           folder / names[0]);
  WritePNG(TimePlot("Mean displacement of each frame", times, result.meanDisplacementBefore, result.meanDisplacementAfter),
           folder / names[1]);
  WritePNG(SpectrumPlot(result, parameters), folder / names[2]);
  WritePNG(FrequencyMap(result, parameters), folder / names[3]);
  WritePNG(FramesPanel(result, parameters), folder / names[4]);
}

} // namespace uraft::report
