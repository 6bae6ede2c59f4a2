#include "uraftUltrasoundSimulator.h"

#include "uraftSimulationTestUtilities.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <vector>

namespace
{

using namespace uraft;
using uraft::test::NCC;

UltrasoundSimulatorParameters
Small(Tissue tissue, unsigned size = 128)
{
  UltrasoundSimulatorParameters p;
  p.width = size;
  p.height = size;
  p.tissue = tissue;
  return p;
}

/** Mean gray level of each row. */
std::vector<double>
RowMeans(const ImageType * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  std::vector<double> means(size[1], 0.0);
  for (unsigned y = 0; y < size[1]; ++y)
  {
    for (unsigned x = 0; x < size[0]; ++x)
    {
      means[y] += image->GetBufferPointer()[y * size[0] + x];
    }
    means[y] /= size[0];
  }
  return means;
}

/** Lag (pixels) at which the mean lateral autocorrelation of the rows [first, last) falls below 1/2. */
double
LateralCorrelationLength(const ImageType * image, unsigned first, unsigned last)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  std::vector<double> correlation(20, 0.0);
  for (unsigned y = first; y < last; ++y)
  {
    const float * row = image->GetBufferPointer() + y * size[0];
    const double mean = std::accumulate(row, row + size[0], 0.0) / size[0];
    for (unsigned lag = 0; lag < correlation.size(); ++lag)
    {
      double sum = 0.0;
      for (unsigned x = 0; x + lag < size[0]; ++x)
      {
        sum += (row[x] - mean) * (row[x + lag] - mean);
      }
      correlation[lag] += sum / (size[0] - lag);
    }
  }
  for (unsigned lag = 1; lag < correlation.size(); ++lag)
  {
    if (correlation[lag] < 0.5 * correlation[0])
    {
      const double above = correlation[lag - 1] / correlation[0] - 0.5;
      const double below = 0.5 - correlation[lag] / correlation[0];
      return lag - 1 + above / (above + below);
    }
  }
  return static_cast<double>(correlation.size());
}

TEST(UltrasoundSimulator, TissueNames)
{
  EXPECT_EQ(TissueFromString("lung"), Tissue::Lung);
  EXPECT_EQ(TissueFromString("Liver"), Tissue::Liver);
  EXPECT_EQ(ToString(Tissue::Lung), "lung");
  EXPECT_EQ(ToString(TissueFromString(ToString(Tissue::Liver))), "liver");
  EXPECT_THROW(TissueFromString("heart"), std::invalid_argument);
}

TEST(UltrasoundSimulator, RejectsInvalidParameters)
{
  auto p = Small(Tissue::Lung);
  p.spacing = 0.0;
  EXPECT_THROW(UltrasoundSimulator{ p }, std::invalid_argument);
  p = Small(Tissue::Lung);
  p.width = 1;
  EXPECT_THROW(UltrasoundSimulator{ p }, std::invalid_argument);
  p = Small(Tissue::Lung);
  p.centerFrequency = -1.0;
  EXPECT_THROW(UltrasoundSimulator{ p }, std::invalid_argument);
}

TEST(UltrasoundSimulator, ImageLooksLikeAScannerOutput)
{
  const UltrasoundSimulator simulator(Small(Tissue::Liver));
  const auto image = simulator.Render();
  const auto size = image->GetLargestPossibleRegion().GetSize();
  EXPECT_EQ(size[0], 128u);
  EXPECT_EQ(size[1], 128u);
  const float * begin = image->GetBufferPointer();
  const float * end = begin + 128 * 128;
  EXPECT_GE(*std::min_element(begin, end), 0.0f);
  EXPECT_LE(*std::max_element(begin, end), 255.0f);
  const double mean = std::accumulate(begin, end, 0.0) / (128.0 * 128.0);
  EXPECT_GT(mean, 50.0);
  EXPECT_LT(mean, 180.0);
  // "several scatterers per resolution cell": tens of thousands for a 25 mm view.
  EXPECT_GT(simulator.NumberOfScatterers(), 10000u);
}

TEST(UltrasoundSimulator, LungShowsPleuraAndALine)
{
  const UltrasoundSimulator simulator(Small(Tissue::Lung, 160));
  const auto image = simulator.Render();
  const auto means = RowMeans(image);
  // The brightest row below the skin is the pleural line, near 40 % depth.
  const auto pleura = std::max_element(means.begin() + 10, means.end()) - means.begin();
  const double depth = 160 * 0.2;
  const double expected = simulator.PleuraDepth(0.5 * 159 * 0.2);
  EXPECT_NEAR(pleura * 0.2, expected, 1.0);
  EXPECT_NEAR(expected / depth, 0.4, 0.05);
  // A fainter copy at twice the depth (A-line) stands out of the lung below.
  const auto twice = static_cast<long>(2 * pleura + 0.5);
  const double aLine = *std::max_element(means.begin() + twice - 3, means.begin() + twice + 4);
  double lung = 0.0;
  for (long y = pleura + 10; y < twice - 8; ++y)
  {
    lung += means[y];
  }
  lung /= static_cast<double>(twice - 8 - pleura - 10);
  EXPECT_GT(aLine, lung + 15.0);
  EXPECT_LT(aLine, means[pleura]);
  EXPECT_GT(means[pleura], lung + 60.0);
}

TEST(UltrasoundSimulator, LiverParenchymaIsFullyDevelopedSpeckle)
{
  // Log-compressed Rayleigh speckle has a standard deviation of 5.57 dB, whatever the echogenicity.
  auto p = Small(Tissue::Liver, 160);
  p.noise = 0.0;
  const UltrasoundSimulator simulator(p);
  const auto image = simulator.Render();
  const auto means = RowMeans(image);
  std::vector<double> values;
  for (unsigned y = 60; y < 150; ++y)
  {
    for (unsigned x = 0; x < 160; ++x)
    {
      const float value = image->GetBufferPointer()[y * 160 + x];
      if (value > 0.0f && value < 255.0f && std::abs(value - means[y]) < 80.0)
      {
        values.push_back(value);
      }
    }
  }
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double variance = 0.0;
  for (double value : values)
  {
    variance += (value - mean) * (value - mean);
  }
  const double decibels = std::sqrt(variance / values.size()) * p.dynamicRange / 255.0;
  EXPECT_GT(decibels, 3.0); // the pixels average the envelope over their footprint, which lowers it somewhat
  EXPECT_LT(decibels, 6.5);
}

TEST(UltrasoundSimulator, BeamWidensAwayFromFocus)
{
  // Speckle is as wide as the beam: at 37-40 mm depth it is wider when focusing at 12 mm than at 38 mm.
  auto p = Small(Tissue::Liver, 200);
  p.seed = 3;
  p.focusDepth = 12.0;
  const auto shallow = UltrasoundSimulator(p).Render();
  p.focusDepth = 38.0;
  const auto deep = UltrasoundSimulator(p).Render();
  const double outOfFocus = LateralCorrelationLength(shallow, 185, 199);
  const double inFocus = LateralCorrelationLength(deep, 185, 199);
  EXPECT_GT(outOfFocus, 1.3 * inFocus) << "in focus " << inFocus << " px, out of focus " << outOfFocus << " px";
  // and near the probe the other way round.
  EXPECT_LT(LateralCorrelationLength(shallow, 55, 65), LateralCorrelationLength(deep, 55, 65));
}

TEST(UltrasoundSimulator, DepthGainCompensatesAttenuation)
{
  // 0.5 dB/(cm MHz) at 5 MHz: 5 dB per cm round trip. Without time-gain compensation the depth darkens by that.
  auto p = Small(Tissue::Liver, 250);
  p.noise = 0.0;
  const auto compensated = RowMeans(UltrasoundSimulator(p).Render());
  p.depthGain = false;
  const auto attenuated = RowMeans(UltrasoundSimulator(p).Render());
  auto band = [](const std::vector<double> & means, unsigned first, unsigned last) {
    return std::accumulate(means.begin() + first, means.begin() + last, 0.0) / (last - first);
  };
  const double drop = band(compensated, 100, 120) - band(attenuated, 100, 120);
  const double expected = 0.5 * 5.0 * 2.0 * 2.2 * 255.0 / p.dynamicRange; // 11 dB at 22 mm, in gray levels
  EXPECT_NEAR(drop, expected, 0.2 * expected);
  EXPECT_NEAR(band(compensated, 2, 6), band(attenuated, 2, 6), 3.0);
}

TEST(UltrasoundSimulator, SameSeedIsBitIdenticalOtherSeedDiffers)
{
  const auto p = Small(Tissue::Lung, 96);
  const auto a = UltrasoundSimulator(p).Render(nullptr, 5);
  const auto b = UltrasoundSimulator(p).Render(nullptr, 5);
  EXPECT_TRUE(test::BitIdentical(a, b));
  auto q = p;
  q.seed = 1;
  const auto c = UltrasoundSimulator(q).Render(nullptr, 5);
  EXPECT_FALSE(test::BitIdentical(a, c));
  EXPECT_LT(NCC(a, c), 0.9);
  // The noise seed only changes the electronic noise: small differences.
  const auto d = UltrasoundSimulator(p).Render(nullptr, 6);
  EXPECT_FALSE(test::BitIdentical(a, d));
  EXPECT_GT(NCC(a, d), 0.98);
}

TEST(UltrasoundSimulator, ZeroDisplacementEqualsNoDisplacement)
{
  const UltrasoundSimulator simulator(Small(Tissue::Liver, 64));
  const auto still = simulator.Render(nullptr, 1);
  const auto zero = simulator.Render(simulator.MakeSimulationGrid(), 1);
  EXPECT_TRUE(test::BitIdentical(still, zero));
}

TEST(UltrasoundSimulator, RandomDeformationIsRecoveredByWarping)
{
  for (const Tissue tissue : { Tissue::Lung, Tissue::Liver })
  {
    const UltrasoundSimulator simulator(Small(tissue));
    const auto reference = simulator.Render(nullptr, 1);
    const SmoothRandomDeformation deformation(simulator.MakeImageGrid(), 1.5, 25.0, 7);
    const auto moved = simulator.Render(deformation.Sample(simulator.MakeSimulationGrid()), 2);
    const auto truth = deformation.Sample(reference);
    EXPECT_NEAR(test::LargestMagnitude(truth), 1.5, 1e-4);
    const auto warped = test::Warp(moved, truth);
    const double before = NCC(moved, reference, 12);
    const double after = NCC(warped, reference, 12);
    EXPECT_GT(after, 0.9) << ToString(tissue) << " before " << before;
    std::cout << ToString(tissue) << ": NCC before " << before << ", after " << after << "\n";
    EXPECT_GT(after, before + 0.2) << ToString(tissue);
  }
}

TEST(UltrasoundSimulator, OutOfPlaneFractionDecorrelates)
{
  const UltrasoundSimulator simulator(Small(Tissue::Liver, 96));
  const auto reference = simulator.Render(nullptr, 1);
  const double half = NCC(simulator.Render(nullptr, 1, 0.5), reference);
  const double full = NCC(simulator.Render(nullptr, 1, 1.0), reference);
  EXPECT_LT(half, 0.9);
  EXPECT_LT(full, half);
  EXPECT_TRUE(test::BitIdentical(simulator.Render(nullptr, 1, 0.0), reference));
}

TEST(UltrasoundSimulator, HonoursGeometry)
{
  auto p = Small(Tissue::Lung, 80);
  p.height = 100;
  p.spacing = 0.35;
  p.origin[0] = -12.0;
  p.origin[1] = 4.0;
  const double angle = 0.3;
  p.direction[0][0] = std::cos(angle);
  p.direction[0][1] = -std::sin(angle);
  p.direction[1][0] = std::sin(angle);
  p.direction[1][1] = std::cos(angle);
  const UltrasoundSimulator simulator(p);
  const auto image = simulator.Render();
  EXPECT_EQ(image->GetLargestPossibleRegion().GetSize()[0], 80u);
  EXPECT_EQ(image->GetLargestPossibleRegion().GetSize()[1], 100u);
  EXPECT_EQ(image->GetSpacing()[0], 0.35);
  EXPECT_EQ(image->GetSpacing()[1], 0.35);
  EXPECT_EQ(image->GetOrigin(), p.origin);
  EXPECT_EQ(image->GetDirection(), p.direction);
  // The simulation grid covers the view with the same spacing and direction.
  const auto grid = simulator.MakeSimulationGrid();
  EXPECT_EQ(grid->GetSpacing(), image->GetSpacing());
  EXPECT_EQ(grid->GetDirection(), image->GetDirection());
  ImageType::PointType last;
  image->TransformIndexToPhysicalPoint({ { 79, 99 } }, last);
  itk::ContinuousIndex<double, 2> inGrid;
  grid->TransformPhysicalPointToContinuousIndex(last, inGrid);
  EXPECT_TRUE(grid->GetLargestPossibleRegion().IsInside(inGrid));
  grid->TransformPhysicalPointToContinuousIndex(p.origin, inGrid);
  EXPECT_TRUE(grid->GetLargestPossibleRegion().IsInside(inGrid));
  // A deformation given in physical space is followed in physical space, whatever the direction.
  const SmoothRandomDeformation deformation(image, 1.5, 15.0, 3);
  const auto truth = deformation.Sample(image);
  const auto warped = test::Warp(simulator.Render(deformation.Sample(grid), 0), truth);
  EXPECT_GT(NCC(warped, image, 10), 0.9);
}

TEST(UltrasoundSimulator, SpacingScalesPhysically)
{
  // The same 32 mm deep view sampled at two spacings shows the pleura at the same depth in mm.
  auto fine = Small(Tissue::Lung, 160);
  fine.spacing = 0.2;
  auto coarse = Small(Tissue::Lung, 80);
  coarse.spacing = 0.4;
  coarse.width = 80;
  const UltrasoundSimulator a(fine);
  const UltrasoundSimulator b(coarse);
  const auto meansA = RowMeans(a.Render());
  const auto meansB = RowMeans(b.Render());
  const double pleuraA = 0.2 * (std::max_element(meansA.begin() + 10, meansA.end()) - meansA.begin());
  const double pleuraB = 0.4 * (std::max_element(meansB.begin() + 5, meansB.end()) - meansB.begin());
  EXPECT_NEAR(pleuraA, pleuraB, 1.0);
  EXPECT_NEAR(pleuraA, 0.4 * 32.0, 2.0);
}

TEST(UltrasoundSimulator, RendersAFullFrameFast)
{
  const UltrasoundSimulator simulator(UltrasoundSimulatorParameters{});
  const auto field = MakeRandomSmoothDisplacement(simulator.MakeSimulationGrid(), 3.0, 20.0, 1);
  simulator.Render(field, 0); // warm up
  const int repetitions = 5;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < repetitions; ++i)
  {
    simulator.Render(field, static_cast<std::uint64_t>(i));
  }
  const double milliseconds =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / repetitions;
  RecordProperty("MillisecondsPerFrame", std::to_string(milliseconds));
  std::cout << "256x256 frame: " << milliseconds << " ms\n";
  EXPECT_LT(milliseconds, 200.0); // typically ~20 ms on one core; generous for loaded machines
}

TEST(SmoothRandomDeformation, IsDeterministicAndScaled)
{
  const UltrasoundSimulator simulator(Small(Tissue::Liver, 64));
  const auto grid = simulator.MakeImageGrid();
  const auto a = MakeRandomSmoothDisplacement(grid, 2.5, 10.0, 4);
  const auto b = MakeRandomSmoothDisplacement(grid, 2.5, 10.0, 4);
  const auto c = MakeRandomSmoothDisplacement(grid, 2.5, 10.0, 5);
  EXPECT_NEAR(test::LargestMagnitude(a), 2.5, 1e-4);
  bool same = true;
  bool different = false;
  for (std::size_t i = 0; i < 64 * 64; ++i)
  {
    same = same && a->GetBufferPointer()[i] == b->GetBufferPointer()[i];
    different = different || a->GetBufferPointer()[i] != c->GetBufferPointer()[i];
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(different);
  // Smooth: neighbouring vectors differ by far less than the magnitude.
  double step = 0.0;
  for (std::size_t y = 0; y < 64; ++y)
  {
    for (std::size_t x = 0; x + 1 < 64; ++x)
    {
      const auto * row = a->GetBufferPointer() + y * 64;
      step = std::max(step, static_cast<double>((row[x + 1] - row[x]).GetNorm()));
    }
  }
  EXPECT_LT(step, 0.25);
  EXPECT_THROW(SmoothRandomDeformation(grid, 1.0, 0.0, 1), std::invalid_argument);
}

} // namespace
