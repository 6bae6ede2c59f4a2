#include "uraftChart.h"

#include "uraftAtomicOutput.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace uraft::plot
{
namespace
{

constexpr int Font = cv::FONT_HERSHEY_SIMPLEX;
constexpr int LineMark = -2;

/** A step of 1, 2 or 5 times a power of ten that cuts the range into about `ticks` parts. */
double NiceStep(double range, int ticks)
{
  if (!(range > 0.0) || !std::isfinite(range))
  {
    return 1.0;
  }
  const double raw = range / ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalized = raw / magnitude;
  const double nice = normalized < 1.5 ? 1.0 : normalized < 3.0 ? 2.0 : normalized < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

int Decimals(double step)
{
  return std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

Axis Checked(Axis axis)
{
  if (axis.logarithmic)
  {
    if (!(axis.lower > 0.0))
    {
      throw std::invalid_argument("a logarithmic axis needs a positive lower bound");
    }
    if (!(axis.upper > axis.lower))
    {
      axis.upper = 10.0 * axis.lower;
    }
  }
  else if (!(axis.upper > axis.lower))
  {
    axis.upper = axis.lower + 1.0;
  }
  return axis;
}

} // namespace

Ticks
RoundTicks(double lower, double upper, int count)
{
  const double step = NiceStep(upper - lower, count);
  Ticks ticks;
  ticks.decimals = Decimals(step);
  for (double value = std::ceil(lower / step) * step; value <= upper + 1e-9 * step; value += step)
  {
    ticks.values.push_back(value);
  }
  return ticks;
}

std::string
Number(double value, int decimals)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(std::max(0, decimals)) << value;
  return text.str();
}

void
Text(cv::Mat & image, const std::string & text, cv::Point origin, double scale, const cv::Scalar & colour,
     int thickness)
{
  cv::putText(image, text, origin, Font, scale, colour, thickness, cv::LINE_AA);
}

cv::Size
TextSize(const std::string & text, double scale, int thickness)
{
  int baseline = 0;
  return cv::getTextSize(text, Font, scale, thickness, &baseline);
}

Chart::Chart(const std::string & title, const Axis & x, const Axis & y, const ChartLayout & layout)
  : m_Canvas(layout.size, CV_8UC3, White)
  , m_Area(90, 50, layout.size.width - 90 - 30 - layout.legendMargin, layout.size.height - 50 - 70)
  , m_X(Checked(x))
  , m_Y(Checked(y))
  , m_LegendMargin(layout.legendMargin)
{
  Text(m_Canvas, title, { m_Area.x, 32 }, 0.7, Black, 2);
  DrawTicks();
  Text(m_Canvas, m_X.label, { m_Area.x + m_Area.width / 2 - TextSize(m_X.label).width / 2, m_Canvas.rows - 18 });
  // The y label, rotated.
  const cv::Size size = TextSize(m_Y.label);
  cv::Mat label(size.height + 10, size.width + 4, CV_8UC3, White);
  Text(label, m_Y.label, { 2, size.height + 3 });
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int top = std::max(0, m_Area.y + m_Area.height / 2 - label.rows / 2);
  if (top + label.rows <= m_Canvas.rows && label.cols + 14 <= m_Area.x)
  {
    label.copyTo(m_Canvas(cv::Rect(14, top, label.cols, label.rows)));
  }
}

void
Chart::DrawTicks()
{
  const int bottom = m_Area.y + m_Area.height;
  if (m_X.logarithmic)
  {
    for (double decade = std::floor(std::log10(m_X.lower)); decade <= std::log10(m_X.upper) + 1e-9; decade += 1.0)
    {
      for (int k = 1; k < 10; ++k)
      {
        const double value = k * std::pow(10.0, decade);
        if (value < m_X.lower * (1.0 - 1e-9) || value > m_X.upper * (1.0 + 1e-9))
        {
          continue;
        }
        const int px = Map(value, m_Y.lower).x;
        cv::line(m_Canvas, { px, m_Area.y }, { px, bottom }, k == 1 ? LightGray : cv::Scalar(242, 242, 242), 1);
        if (k == 1)
        {
          std::ostringstream label;
          label << value;
          Text(m_Canvas, label.str(), { px - TextSize(label.str(), 0.45).width / 2, bottom + 20 }, 0.45);
        }
      }
    }
  }
  else
  {
    const Ticks ticks = RoundTicks(m_X.lower, m_X.upper, 8);
    for (const double x : ticks.values)
    {
      const int px = Map(x, m_Y.lower).x;
      cv::line(m_Canvas, { px, m_Area.y }, { px, bottom }, LightGray, 1);
      const std::string label = Number(x, ticks.decimals);
      Text(m_Canvas, label, { px - TextSize(label, 0.45).width / 2, bottom + 20 }, 0.45);
    }
  }
  const Ticks ticks = RoundTicks(m_Y.lower, m_Y.upper, 6);
  for (const double y : ticks.values)
  {
    const int py = Map(m_X.lower, y).y;
    cv::line(m_Canvas, { m_Area.x, py }, { m_Area.x + m_Area.width, py }, LightGray, 1);
    const std::string label = Number(y, ticks.decimals);
    Text(m_Canvas, label, { m_Area.x - 8 - TextSize(label, 0.45).width, py + 5 }, 0.45);
  }
}

double
Chart::Fraction(const Axis & axis, double value) const
{
  if (axis.logarithmic)
  {
    return std::log10(std::max(value, 1e-300) / axis.lower) / std::log10(axis.upper / axis.lower);
  }
  return (value - axis.lower) / (axis.upper - axis.lower);
}

cv::Point
Chart::Map(double x, double y) const
{
  const double u = std::clamp(Fraction(m_X, x), 0.0, 1.0);
  const double v = std::clamp(Fraction(m_Y, y), 0.0, 1.0);
  return { m_Area.x + static_cast<int>(std::lround(u * m_Area.width)),
           m_Area.y + m_Area.height - static_cast<int>(std::lround(v * m_Area.height)) };
}

void
Chart::Line(const std::vector<double> & x, const std::vector<double> & y, const cv::Scalar & colour,
            const std::string & legend, int thickness)
{
  std::vector<cv::Point> points;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
  {
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] >= m_X.lower && x[i] <= m_X.upper)
    {
      points.push_back(Map(x[i], y[i]));
    }
  }
  if (points.size() >= 2)
  {
    cv::polylines(m_Canvas, points, false, colour, thickness, cv::LINE_AA);
  }
  else if (points.size() == 1)
  {
    cv::circle(m_Canvas, points.front(), 3, colour, cv::FILLED, cv::LINE_AA);
  }
  if (!legend.empty())
  {
    m_Legend.push_back({ legend, colour, LineMark });
  }
}

void
Chart::Points(const std::vector<double> & x, const std::vector<double> & y, const cv::Scalar & colour,
              const std::string & legend, int marker)
{
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
  {
    if (std::isfinite(x[i]) && std::isfinite(y[i]))
    {
      if (marker == FilledCircle)
      {
        cv::circle(m_Canvas, Map(x[i], y[i]), 4, colour, cv::FILLED, cv::LINE_AA);
      }
      else
      {
        cv::drawMarker(m_Canvas, Map(x[i], y[i]), colour, marker, 16, 3, cv::LINE_AA);
      }
    }
  }
  if (!legend.empty())
  {
    m_Legend.push_back({ legend, colour, marker });
  }
}

void
Chart::Band(double xa, double xb, const cv::Scalar & colour)
{
  const int a = Map(xa, m_Y.lower).x;
  const int b = Map(xb, m_Y.lower).x;
  if (b > a)
  {
    cv::Mat roi = m_Canvas(cv::Rect(a, m_Area.y, b - a, m_Area.height));
    const cv::Mat tint(roi.size(), roi.type(), colour);
    cv::addWeighted(roi, 0.4, tint, 0.6, 0.0, roi);
  }
}

void
Chart::VerticalLine(double x, const cv::Scalar & colour, const std::string & label)
{
  const int px = Map(x, m_Y.lower).x;
  for (int y = m_Area.y; y < m_Area.y + m_Area.height; y += 12)
  {
    cv::line(m_Canvas, { px, y }, { px, std::min(y + 6, m_Area.y + m_Area.height) }, colour, 2, cv::LINE_AA);
  }
  if (!label.empty())
  {
    const int width = TextSize(label, 0.55, 2).width;
    const int left = px + 8 + width < m_Area.x + m_Area.width ? px + 8 : px - 8 - width;
    Text(m_Canvas, label, { left, m_Area.y + 22 }, 0.55, colour, 2);
  }
}

void
Chart::Ring(double x, double y, const cv::Scalar & colour)
{
  cv::circle(m_Canvas, Map(x, y), 6, colour, 2, cv::LINE_AA);
}

void
Chart::Message(const std::string & text)
{
  Text(m_Canvas, text, { m_Area.x + m_Area.width / 2 - TextSize(text, 0.7).width / 2, m_Area.y + m_Area.height / 2 },
       0.7);
}

cv::Mat
Chart::Finish()
{
  cv::rectangle(m_Canvas, m_Area, Black, 1);
  int width = 0;
  for (const auto & entry : m_Legend)
  {
    width = std::max(width, TextSize(entry.label).width);
  }
  const int x = m_LegendMargin > 0 ? m_Area.x + m_Area.width + 24 : m_Area.x + m_Area.width - width - 60;
  int y = m_Area.y + 12;
  if (!m_Legend.empty() && m_LegendMargin == 0)
  {
    const cv::Rect box(x - 8, y - 4, width + 64, 24 * static_cast<int>(m_Legend.size()) + 6);
    cv::rectangle(m_Canvas, box, White, cv::FILLED);
    cv::rectangle(m_Canvas, box, Gray, 1);
  }
  for (const auto & entry : m_Legend)
  {
    if (entry.marker == LineMark)
    {
      cv::line(m_Canvas, { x, y + 9 }, { x + 36, y + 9 }, entry.colour, 3, cv::LINE_AA);
    }
    else if (entry.marker == FilledCircle)
    {
      cv::circle(m_Canvas, { x + 18, y + 9 }, 4, entry.colour, cv::FILLED, cv::LINE_AA);
    }
    else
    {
      cv::drawMarker(m_Canvas, { x + 18, y + 9 }, entry.colour, entry.marker, 14, 3, cv::LINE_AA);
    }
    Text(m_Canvas, entry.label, { x + 44, y + 14 }, m_LegendMargin > 0 ? 0.48 : 0.5);
    y += 24;
  }
  return m_Canvas;
}

cv::Mat
StackVertically(const std::vector<cv::Mat> & images)
{
  cv::Mat stacked;
  cv::vconcat(images, stacked);
  return stacked;
}

void
WritePNG(const cv::Mat & image, const std::filesystem::path & path)
{
  AtomicOutput output(path);
  if (!cv::imwrite(output.TemporaryPath().string(), image))
  {
    throw std::runtime_error("cannot write " + path.string());
  }
  output.Commit();
}

} // namespace uraft::plot
