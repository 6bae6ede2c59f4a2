#include "URAFTTrainingPlot.h"

#include "uraftChart.h"

#include <algorithm>
#include <fstream>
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

  // Raw loss, and its running mean over 50 steps.
  std::vector<double> mean;
  double sum = 0.0;
  const std::size_t window = 50;
  for (std::size_t i = 0; i < loss.values.size(); ++i)
  {
    sum += loss.values[i];
    if (i >= window)
    {
      sum -= loss.values[i - window];
    }
    mean.push_back(sum / static_cast<double>(std::min(i + 1, window)));
  }
  using namespace uraft::plot;
  const Axis steps{ "step", 0.0, std::max(1.0, loss.steps.back()) };
  const ChartLayout layout{ { 960, 400 }, 0 };
  Chart lossChart("U-RAFT training loss", steps,
                  { "loss", 0.0, 1.05 * *std::max_element(loss.values.begin(), loss.values.end()) }, layout);
  lossChart.Line(loss.steps, loss.values, LightBlue, "loss", 1);
  lossChart.Line(loss.steps, mean, Blue, "50-step mean");
  const double epeMax =
    validation.values.empty() ? 1.0 : *std::max_element(validation.values.begin(), validation.values.end());
  Chart validationChart("Validation end-point error", steps, { "EPE (px)", 0.0, 1.05 * epeMax }, layout);
  validationChart.Line(validation.steps, validation.values, Red);
  validationChart.Points(validation.steps, validation.values, Red, "validation pairs");
  if (validation.steps.empty())
  {
    validationChart.Message("no validation in this log");
  }
  WritePNG(StackVertically({ lossChart.Finish(), validationChart.Finish() }), png);
}
