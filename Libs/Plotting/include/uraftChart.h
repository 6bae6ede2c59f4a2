#ifndef uraftChart_h
#define uraftChart_h

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace uraft::plot
{

// Colours of the project's plots (OpenCV's BGR order).
inline const cv::Scalar Black(0, 0, 0);
inline const cv::Scalar Gray(150, 150, 150);
inline const cv::Scalar LightGray(225, 225, 225);
inline const cv::Scalar White(255, 255, 255);
inline const cv::Scalar Blue(180, 90, 20);
inline const cv::Scalar LightBlue(220, 180, 140);
inline const cv::Scalar Orange(20, 130, 240);
inline const cv::Scalar Red(40, 40, 215);
inline const cv::Scalar Green(60, 160, 60);
inline const cv::Scalar Purple(160, 40, 160);
inline const cv::Scalar BandColour(235, 225, 205);

/** One axis of a chart: its label and range; a logarithmic axis needs a positive lower bound and has a grid line at
 *  every 1 to 9 times a power of ten. */
struct Axis
{
  std::string label;
  double lower = 0.0;
  double upper = 1.0;
  bool logarithmic = false;
};

/** Where a chart's legend goes: inside the plot area, top right, or in a margin of this width right of it. */
struct ChartLayout
{
  cv::Size size{ 960, 540 };
  int legendMargin = 0;
};

/** Marks of Chart::Points: OpenCV's cv::MarkerTypes, or a filled circle. */
constexpr int FilledCircle = -1;

/** A chart drawn with OpenCV's drawing functions, for the report, the training plot and the benchmark: a title,
 *  axes with ticks at round values, a grid, lines, points, bands and a legend. (VTK's charts render through OpenGL,
 *  which a headless machine lacks; these need only lines, marks and text.) Values out of the axes' range are
 *  clamped to the frame. */
class Chart
{
public:
  Chart(const std::string & title, const Axis & x, const Axis & y, const ChartLayout & layout = {});

  /** A polyline through the points (x[i], y[i]) with finite values inside the x range. */
  void Line(const std::vector<double> & x, const std::vector<double> & y, const cv::Scalar & colour,
            const std::string & legend = {}, int thickness = 2);
  /** A mark at every point. */
  void Points(const std::vector<double> & x, const std::vector<double> & y, const cv::Scalar & colour,
              const std::string & legend = {}, int marker = FilledCircle);
  /** The x range [xa, xb] tinted over the plot's height. */
  void Band(double xa, double xb, const cv::Scalar & colour);
  /** A dashed vertical line at x, labelled at its top. */
  void VerticalLine(double x, const cv::Scalar & colour, const std::string & label);
  /** A ring around one point. */
  void Ring(double x, double y, const cv::Scalar & colour);
  /** A line of text in the middle of the plot, for a chart without data. */
  void Message(const std::string & text);

  /** The chart with its frame and legend. */
  cv::Mat Finish();

  /** The pixel of a value. */
  cv::Point Map(double x, double y) const;

private:
  double Fraction(const Axis & axis, double value) const;
  void DrawTicks();

  struct LegendEntry
  {
    std::string label;
    cv::Scalar colour;
    int marker; ///< FilledCircle or a cv::MarkerTypes; -2 for a line
  };

  cv::Mat m_Canvas;
  cv::Rect m_Area;
  Axis m_X, m_Y;
  int m_LegendMargin;
  std::vector<LegendEntry> m_Legend;
};

/** Round values (1, 2 or 5 times a power of ten apart) that cut [lower, upper] into about `count` parts, and the
 *  decimals that print them. */
struct Ticks
{
  std::vector<double> values;
  int decimals = 0;
};
Ticks RoundTicks(double lower, double upper, int count);

/** `value` with `decimals` digits after the point. */
std::string Number(double value, int decimals);

/** Text in the charts' font (OpenCV's Hershey simplex), anti-aliased, from its baseline's left end. */
void Text(cv::Mat & image, const std::string & text, cv::Point origin, double scale = 0.5,
          const cv::Scalar & colour = Black, int thickness = 1);
cv::Size TextSize(const std::string & text, double scale = 0.5, int thickness = 1);

/** Stacks images of one width from top to bottom. */
cv::Mat StackVertically(const std::vector<cv::Mat> & images);

/** Writes the image as a PNG through a temporary file renamed into place; throws std::runtime_error on failure. */
void WritePNG(const cv::Mat & image, const std::filesystem::path & path);

} // namespace uraft::plot

#endif
