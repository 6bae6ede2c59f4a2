#include "uraftChart.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

using namespace uraft::plot;

namespace
{

bool HasColour(const cv::Mat & image, const cv::Scalar & colour)
{
  cv::Mat mask;
  cv::inRange(image, colour, colour, mask);
  return cv::countNonZero(mask) > 0;
}

} // namespace

TEST(Chart, MapsTheAxesRangeOntoThePlotArea)
{
  Chart chart("title", { "x", 0.0, 10.0 }, { "y", -1.0, 1.0 });
  const cv::Point lowerLeft = chart.Map(0.0, -1.0);
  const cv::Point upperRight = chart.Map(10.0, 1.0);
  EXPECT_LT(lowerLeft.x, upperRight.x);
  EXPECT_GT(lowerLeft.y, upperRight.y); // y grows upward
  const cv::Point middle = chart.Map(5.0, 0.0);
  EXPECT_NEAR(middle.x, (lowerLeft.x + upperRight.x) / 2, 1);
  EXPECT_NEAR(middle.y, (lowerLeft.y + upperRight.y) / 2, 1);
  EXPECT_EQ(chart.Map(20.0, 5.0), upperRight); // clamped to the frame
}

TEST(Chart, ALogarithmicAxisPutsEachDecadeAtTheSameWidth)
{
  Chart chart("title", { "ms", 1.0, 1000.0, true }, { "px", 0.0, 1.0 });
  const int one = chart.Map(1.0, 0.0).x, ten = chart.Map(10.0, 0.0).x, hundred = chart.Map(100.0, 0.0).x;
  EXPECT_NEAR(ten - one, hundred - ten, 1);
  EXPECT_THROW(Chart("title", { "ms", 0.0, 10.0, true }, { "px", 0.0, 1.0 }), std::invalid_argument);
}

TEST(Chart, DrawsItsSeriesAndLegendInTheirColours)
{
  Chart chart("title", { "x", 0.0, 10.0 }, { "y", 0.0, 10.0 });
  chart.Line({ 0.0, 5.0, 10.0 }, { 0.0, 5.0, 10.0 }, Blue, "line");
  chart.Points({ 2.0 }, { 8.0 }, Red, "points", cv::MARKER_SQUARE);
  const cv::Mat image = chart.Finish();
  EXPECT_EQ(image.size(), cv::Size(960, 540));
  EXPECT_TRUE(HasColour(image, Blue));
  EXPECT_TRUE(HasColour(image, Red));
  EXPECT_FALSE(HasColour(image, Purple));
}

TEST(Chart, WritesAPNGAtomically)
{
  const auto folder = std::filesystem::temp_directory_path() / "uraft-chart-test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  Chart chart("title", { "x", 0.0, 1.0 }, { "y", 0.0, 1.0 }, { { 600, 400 }, 200 });
  chart.Message("no data");
  WritePNG(chart.Finish(), folder / "chart.png");
  const cv::Mat read = cv::imread((folder / "chart.png").string());
  EXPECT_EQ(read.size(), cv::Size(600, 400));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()), 1);
  EXPECT_THROW(WritePNG(chart.Finish(), folder / "missing" / "chart.png"), std::runtime_error);
  std::filesystem::remove_all(folder);
}
