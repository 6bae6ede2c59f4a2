#include "uraftRespiratorySimulation.h"

#include "uraftSimulationTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

namespace
{

using namespace uraft;
using uraft::test::NCC;

constexpr double Pi = 3.141592653589793;

RespiratorySimulationParameters
Small(Tissue tissue)
{
  RespiratorySimulationParameters p;
  p.width = 128;
  p.height = 128;
  p.spacing = 0.3;
  p.tissue = tissue;
  p.amplitude = 2.0;
  p.numberOfFrames = 12;
  p.frameRate = 3.0; // one breath in 12 frames
  p.startPhase = 0.0; // frame 0 at end-exhalation
  return p;
}

/** Breathing rate (breaths/min) at the peak of the spectrum of `signal` sampled at `frameRate`, and the bin width. */
std::pair<double, double>
SpectralPeak(const std::vector<double> & signal, double frameRate)
{
  const std::size_t n = signal.size();
  double mean = 0.0;
  for (double value : signal)
  {
    mean += value / n;
  }
  std::size_t best = 1;
  double bestPower = -1.0;
  for (std::size_t k = 1; k < n / 2; ++k)
  {
    std::complex<double> sum = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      sum += (signal[i] - mean) * std::polar(1.0, -2.0 * Pi * static_cast<double>(k * i) / n);
    }
    if (std::norm(sum) > bestPower)
    {
      bestPower = std::norm(sum);
      best = k;
    }
  }
  const double bin = 60.0 * frameRate / n;
  return { best * bin, bin };
}

TEST(BreathingSignal, FollowsTheLujanProfile)
{
  const BreathingSignal signal(15.0, 2.0, 0.0, 3, 0.0, 30.0, 1);
  const double period = 4.0;
  EXPECT_NEAR(signal.Value(0.0), 0.0, 1e-12);
  EXPECT_NEAR(signal.Value(0.5 * period), 2.0, 1e-12);
  EXPECT_NEAR(signal.Value(period), 0.0, 1e-9);
  // cos^{2n} shape: a long rest at exhalation; at a quarter cycle, (1/2)^n of the amplitude.
  EXPECT_NEAR(signal.Value(0.25 * period), 2.0 * std::pow(0.5, 3), 1e-9);
  EXPECT_NEAR(signal.MeanRate(0.0, 30.0), 15.0, 1e-9);
  EXPECT_NEAR(signal.Phase(10.0), 2.5, 1e-9);
}

TEST(BreathingSignal, CyclesVaryButStayContinuous)
{
  const BreathingSignal signal(15.3, 1.0, 0.1, 3, 0.3, 120.0, 9);
  double previous = signal.Value(0.0);
  double largest = 0.0;
  double smallestPeak = 10.0;
  double largestPeak = 0.0;
  double cyclePeak = 0.0;
  double lastPhase = signal.Phase(0.0);
  for (double t = 0.001; t <= 120.0; t += 0.001)
  {
    const double value = signal.Value(t);
    EXPECT_LT(std::abs(value - previous), 0.01) << "t = " << t;
    EXPECT_GE(value, 0.0);
    previous = value;
    largest = std::max(largest, value);
    cyclePeak = std::max(cyclePeak, value);
    const double phase = signal.Phase(t);
    EXPECT_GE(phase, lastPhase);
    if (std::floor(phase) > std::floor(lastPhase))
    {
      smallestPeak = std::min(smallestPeak, cyclePeak);
      largestPeak = std::max(largestPeak, cyclePeak);
      cyclePeak = 0.0;
    }
    lastPhase = phase;
  }
  EXPECT_LE(largest, 1.5);
  EXPECT_GT(largestPeak - smallestPeak, 0.05); // amplitudes differ between cycles
  EXPECT_NEAR(signal.MeanRate(0.0, 120.0), 15.3, 1.5);
  EXPECT_NE(signal.MeanRate(0.0, 120.0), 15.3);
}

TEST(RespiratorySimulation, GroundTruthWarpsEveryFrameOntoFrameZero)
{
  for (const Tissue tissue : { Tissue::Lung, Tissue::Liver })
  {
    const auto p = Small(tissue);
    const auto simulation = SimulateRespiratoryUltrasound(p);
    ASSERT_EQ(simulation.sequence.frames.size(), 12u);
    ASSERT_EQ(simulation.groundTruth.fields.size(), 12u);
    EXPECT_EQ(test::LargestMagnitude(simulation.groundTruth.fields[0]), 0.0);
    const auto * reference = simulation.sequence.frames[0].GetPointer();
    int checked = 0;
    for (std::size_t i = 1; i < 12; ++i)
    {
      const auto * field = simulation.groundTruth.fields[i].GetPointer();
      if (test::LargestMagnitude(field) < 0.5)
      {
        continue; // near exhalation the frames barely move
      }
      ++checked;
      const auto * frame = simulation.sequence.frames[i].GetPointer();
      const auto warped = test::Warp(frame, field);
      const unsigned border = 12; // beyond it the warp may sample outside the frame
      const double nccBefore = NCC(frame, reference, border);
      const double nccAfter = NCC(warped, reference, border);
      const double maeBefore = test::MeanAbsoluteError(frame, reference, border);
      const double maeAfter = test::MeanAbsoluteError(warped, reference, border);
      EXPECT_GT(nccAfter, 0.9) << ToString(tissue) << " frame " << i;
      EXPECT_GT(nccAfter, nccBefore + 0.2) << ToString(tissue) << " frame " << i;
      EXPECT_LT(maeAfter, 0.6 * maeBefore) << ToString(tissue) << " frame " << i;
    }
    EXPECT_GE(checked, 5) << ToString(tissue);
  }
}

TEST(RespiratorySimulation, SameSeedIsBitIdenticalOtherSeedDiffers)
{
  auto p = Small(Tissue::Lung);
  p.width = 64;
  p.height = 64;
  p.numberOfFrames = 4;
  p.startPhase = -1.0; // drawn from the seed
  p.outOfPlane = 0.5;
  const auto a = SimulateRespiratoryUltrasound(p);
  const auto b = SimulateRespiratoryUltrasound(p);
  for (std::size_t i = 0; i < 4; ++i)
  {
    EXPECT_TRUE(test::BitIdentical(a.sequence.frames[i], b.sequence.frames[i])) << i;
    const std::size_t count = 64 * 64;
    for (std::size_t k = 0; k < count; ++k)
    {
      ASSERT_EQ(a.groundTruth.fields[i]->GetBufferPointer()[k], b.groundTruth.fields[i]->GetBufferPointer()[k]);
    }
  }
  EXPECT_EQ(a.respirationRate, b.respirationRate);
  p.seed = 12;
  const auto c = SimulateRespiratoryUltrasound(p);
  EXPECT_FALSE(test::BitIdentical(a.sequence.frames[0], c.sequence.frames[0]));
  EXPECT_LT(NCC(a.sequence.frames[0], c.sequence.frames[0]), 0.9);
  EXPECT_NE(a.respirationRate, c.respirationRate);
}

TEST(RespiratorySimulation, MotionSpectrumPeaksAtTheRespirationRate)
{
  for (const auto & [rate, seed] : { std::pair{ 15.3, 0ull }, std::pair{ 22.0, 5ull } })
  {
    RespiratorySimulationParameters p;
    p.width = 32;
    p.height = 48;
    p.spacing = 0.6;
    p.numberOfFrames = 480; // 60 s at 8 frames/s: bins of 1 breath/min
    p.frameRate = 8.0;
    p.respirationRate = rate;
    p.seed = seed;
    const auto simulation = SimulateRespiratoryUltrasound(p);
    std::vector<double> axial;
    for (const auto & field : simulation.groundTruth.fields)
    {
      double sum = 0.0;
      const std::size_t count = field->GetBufferedRegion().GetNumberOfPixels();
      for (std::size_t k = 0; k < count; ++k)
      {
        sum += field->GetBufferPointer()[k][1];
      }
      axial.push_back(sum / count);
    }
    const auto [peak, bin] = SpectralPeak(axial, p.frameRate);
    EXPECT_NEAR(peak, rate, bin * 1.0001) << "requested " << rate;
    EXPECT_NEAR(simulation.respirationRate, rate, bin * 1.0001);
    EXPECT_NEAR(peak, simulation.respirationRate, bin * 1.5); // cycle-to-cycle variability spreads the peak
  }
}

TEST(RespiratorySimulation, HonoursSpacingTimingAndAmplitude)
{
  auto p = Small(Tissue::Liver);
  p.width = 60;
  p.height = 90;
  p.spacing = 0.45;
  p.cycleVariability = 0.0;
  p.amplitude = 2.5;
  p.numberOfFrames = 7;
  p.frameRate = 2.0;
  p.respirationRate = 30.0; // frame 2 is at the peak of the first breath, frame 4 at the end of it
  const auto simulation = SimulateRespiratoryUltrasound(p);
  ASSERT_EQ(simulation.sequence.frames.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i)
  {
    const auto * frame = simulation.sequence.frames[i].GetPointer();
    const auto * field = simulation.groundTruth.fields[i].GetPointer();
    EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[0], 60u);
    EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[1], 90u);
    EXPECT_EQ(frame->GetSpacing()[0], 0.45);
    EXPECT_EQ(frame->GetSpacing()[1], 0.45);
    EXPECT_EQ(field->GetLargestPossibleRegion(), frame->GetLargestPossibleRegion());
    EXPECT_EQ(field->GetSpacing(), frame->GetSpacing());
    EXPECT_EQ(field->GetOrigin(), frame->GetOrigin());
    EXPECT_NEAR(simulation.sequence.timestamps[i], i / 2.0, 1e-12);
    EXPECT_NEAR(simulation.groundTruth.timestamps[i], i / 2.0, 1e-12);
  }
  EXPECT_NEAR(simulation.sequence.FrameRate(), 2.0, 1e-9);
  // The amplitude is the largest displacement in the view at the peak of a breath.
  EXPECT_NEAR(test::LargestMagnitude(simulation.groundTruth.fields[2]), 2.5, 1e-3);
  EXPECT_NEAR(simulation.breathing[2], 1.0, 1e-9);
  EXPECT_NEAR(test::LargestMagnitude(simulation.groundTruth.fields[4]), 0.0, 1e-3);
  EXPECT_NEAR(simulation.respirationRate, 30.0, 1e-9);
  // Mostly axial and growing with depth: the bottom row moves more than the top rows.
  const auto * field = simulation.groundTruth.fields[2].GetPointer();
  double top = 0.0;
  double bottom = 0.0;
  double lateral = 0.0;
  for (unsigned x = 0; x < 60; ++x)
  {
    top += std::abs(field->GetBufferPointer()[5 * 60 + x][1]) / 60;
    bottom += std::abs(field->GetBufferPointer()[89 * 60 + x][1]) / 60;
    lateral += std::abs(field->GetBufferPointer()[89 * 60 + x][0]) / 60;
  }
  EXPECT_GT(bottom, 5.0 * top);
  EXPECT_GT(bottom, 1.5 * lateral);
  EXPECT_GT(lateral, 0.05 * bottom);
}

TEST(RespiratorySimulation, GroundTruthIsInPhysicalSpace)
{
  // Rotating the image's direction rotates the displacement vectors; the tissue moves the same way in the
  // probe's frame.
  auto p = Small(Tissue::Lung);
  p.width = 64;
  p.height = 64;
  p.numberOfFrames = 3;
  p.frameRate = 1.0;
  const auto straight = SimulateRespiratoryUltrasound(p);
  const double angle = 0.4;
  p.direction[0][0] = std::cos(angle);
  p.direction[0][1] = -std::sin(angle);
  p.direction[1][0] = std::sin(angle);
  p.direction[1][1] = std::cos(angle);
  p.origin[0] = 5.0;
  p.origin[1] = -3.0;
  const auto rotated = SimulateRespiratoryUltrasound(p);
  const auto & a = straight.groundTruth.fields[2];
  const auto & b = rotated.groundTruth.fields[2];
  EXPECT_EQ(b->GetDirection(), p.direction);
  EXPECT_EQ(b->GetOrigin(), p.origin);
  double error = 0.0;
  for (std::size_t k = 0; k < 64 * 64; ++k)
  {
    const auto & u = a->GetBufferPointer()[k];
    const auto & v = b->GetBufferPointer()[k];
    error = std::max(error, std::abs(std::cos(angle) * u[0] - std::sin(angle) * u[1] - v[0]) +
                              std::abs(std::sin(angle) * u[0] + std::cos(angle) * u[1] - v[1]));
  }
  EXPECT_LT(error, 1e-4);
  EXPECT_GT(test::LargestMagnitude(a), 0.5);
  EXPECT_GT(NCC(straight.sequence.frames[2], rotated.sequence.frames[2]), 0.999);
  const auto warped = test::Warp(rotated.sequence.frames[2], b);
  EXPECT_GT(NCC(warped, rotated.sequence.frames[0], 8), 0.9);
}

TEST(RespiratorySimulation, LungSlidesUnderThePleura)
{
  auto p = Small(Tissue::Lung);
  p.lateralMotion = 0.0;
  p.numberOfFrames = 3;
  p.frameRate = 1.0;
  const auto simulation = SimulateRespiratoryUltrasound(p);
  const auto * field = simulation.groundTruth.fields[2].GetPointer();
  // Lateral displacement jumps across the pleura (~40 % depth) and is flat above and below it.
  auto lateralAt = [&](unsigned row) {
    double sum = 0.0;
    for (unsigned x = 0; x < 128; ++x)
    {
      sum += field->GetBufferPointer()[row * 128 + x][0];
    }
    return sum / 128;
  };
  const double above = lateralAt(30);
  const double below = lateralAt(80);
  EXPECT_LT(std::abs(above), 0.05);
  EXPECT_GT(std::abs(below), 0.2);
  EXPECT_NEAR(lateralAt(110), below, 0.05 * std::abs(below));
}

TEST(RespiratorySimulation, OutOfPlaneMotionDecorrelatesWithBreathDepth)
{
  auto p = Small(Tissue::Liver);
  p.width = 96;
  p.height = 96;
  p.numberOfFrames = 7;
  p.frameRate = 1.5; // frame 3 near the peak
  const auto inPlane = SimulateRespiratoryUltrasound(p);
  p.outOfPlane = 0.8;
  const auto outOfPlane = SimulateRespiratoryUltrasound(p);
  EXPECT_TRUE(test::BitIdentical(inPlane.sequence.frames[0], outOfPlane.sequence.frames[0]));
  const auto warpedIn = test::Warp(inPlane.sequence.frames[3], inPlane.groundTruth.fields[3]);
  const auto warpedOut = test::Warp(outOfPlane.sequence.frames[3], outOfPlane.groundTruth.fields[3]);
  const double nccIn = NCC(warpedIn, inPlane.sequence.frames[0], 10);
  const double nccOut = NCC(warpedOut, outOfPlane.sequence.frames[0], 10);
  EXPECT_GT(nccIn, 0.9);
  EXPECT_LT(nccOut, nccIn - 0.2);
}

TEST(RespiratorySimulation, RejectsInvalidParameters)
{
  auto p = Small(Tissue::Lung);
  p.numberOfFrames = 0;
  EXPECT_THROW(SimulateRespiratoryUltrasound(p), std::invalid_argument);
  p = Small(Tissue::Lung);
  p.frameRate = 0.0;
  EXPECT_THROW(SimulateRespiratoryUltrasound(p), std::invalid_argument);
  p = Small(Tissue::Lung);
  p.outOfPlane = 1.5;
  EXPECT_THROW(SimulateRespiratoryUltrasound(p), std::invalid_argument);
}

} // namespace
