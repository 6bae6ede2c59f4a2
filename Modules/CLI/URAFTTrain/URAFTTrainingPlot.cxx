#include "URAFTTrainingPlot.h"

#include "uraftAtomicOutput.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{

struct Series
{
  std::vector<double> steps, values;
};

std::string
Format(double value, int precision)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(precision) << value;
  return text.str();
}

} // namespace

void
PlotTrainingLog(const std::filesystem::path & log, const std::filesystem::path & png)
{
  std::ifstream in(log);
  if (!in)
  {
    throw std::runtime_error("cannot read training log " + log.string());
  }
  Series loss, validation;
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line))
  {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');)
    {
      cells.push_back(cell);
    }
    if (cells.size() < 6)
    {
      continue;
    }
    const double step = std::stod(cells[0]);
    loss.steps.push_back(step);
    loss.values.push_back(std::stod(cells[1]));
    if (!cells[5].empty())
    {
      validation.steps.push_back(step);
      validation.values.push_back(std::stod(cells[5]));
    }
  }
  if (loss.steps.empty())
  {
    throw std::runtime_error("training log " + log.string() + " has no steps");
  }

  const int width = 900, height = 520, left = 80, right = 80, top = 50, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double lastStep = loss.steps.back();
  const double lossMax = *std::max_element(loss.values.begin(), loss.values.end());
  const double epeMax = validation.values.empty() ? 1.0 : *std::max_element(validation.values.begin(), validation.values.end());
  auto x = [&](double step) { return left + static_cast<int>((width - left - right) * step / std::max(1.0, lastStep)); };
  auto y = [&](double value, double maximum) {
    return height - bottom - static_cast<int>((height - top - bottom) * value / std::max(1e-9, maximum * 1.05));
  };
  // OpenCV colours are BGR: light and dark blue for the loss, red for the validation error.
  const cv::Scalar axis(60, 60, 60), lossColour(200, 160, 120), meanColour(160, 90, 30), epeColour(40, 40, 220);
  cv::rectangle(image, { left, top }, { width - right, height - bottom }, axis, 1);
  for (int tick = 0; tick <= 5; ++tick)
  {
    const double step = lastStep * tick / 5.0;
    cv::putText(image, Format(step, 0), { x(step) - 15, height - bottom + 20 }, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
    const double l = lossMax * 1.05 * tick / 5.0;
    cv::putText(image, Format(l, 2), { 20, y(l, lossMax) + 4 }, cv::FONT_HERSHEY_SIMPLEX, 0.45, meanColour, 1, cv::LINE_AA);
    const double e = epeMax * 1.05 * tick / 5.0;
    cv::putText(image, Format(e, 2), { width - right + 8, y(e, epeMax) + 4 }, cv::FONT_HERSHEY_SIMPLEX, 0.45, epeColour, 1, cv::LINE_AA);
  }
  // Raw loss, then a running mean over 50 steps.
  for (size_t i = 1; i < loss.steps.size(); ++i)
  {
    cv::line(image, { x(loss.steps[i - 1]), y(loss.values[i - 1], lossMax) }, { x(loss.steps[i]), y(loss.values[i], lossMax) }, lossColour, 1, cv::LINE_AA);
  }
  std::vector<cv::Point> mean;
  double sum = 0.0;
  const size_t window = 50;
  for (size_t i = 0; i < loss.values.size(); ++i)
  {
    sum += loss.values[i];
    if (i >= window)
    {
      sum -= loss.values[i - window];
    }
    mean.emplace_back(x(loss.steps[i]), y(sum / static_cast<double>(std::min(i + 1, window)), lossMax));
  }
  cv::polylines(image, mean, false, meanColour, 2, cv::LINE_AA);
  for (size_t i = 0; i < validation.steps.size(); ++i)
  {
    const cv::Point point(x(validation.steps[i]), y(validation.values[i], epeMax));
    if (i > 0)
    {
      cv::line(image, { x(validation.steps[i - 1]), y(validation.values[i - 1], epeMax) }, point, epeColour, 2, cv::LINE_AA);
    }
    cv::circle(image, point, 4, epeColour, cv::FILLED, cv::LINE_AA);
  }
  cv::putText(image, "U-RAFT training: loss (blue, 50-step mean) and validation EPE in px (red)", { left, 30 },
              cv::FONT_HERSHEY_SIMPLEX, 0.55, axis, 1, cv::LINE_AA);
  cv::putText(image, "step", { width / 2 - 15, height - 15 }, cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1, cv::LINE_AA);

  uraft::AtomicOutput output(png);
  if (!cv::imwrite(output.TemporaryPath().string(), image))
  {
    throw std::runtime_error("cannot write " + png.string());
  }
  output.Commit();
}
