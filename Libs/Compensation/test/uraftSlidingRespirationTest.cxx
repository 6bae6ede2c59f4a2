#include "uraftSlidingRespiration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

using namespace uraft;

namespace
{

/** A breathing-like signal: 1.5 mm at `rate` breaths/min, maximum at t = 0, on a slow drift. */
double Breathing(double t, double rate)
{
  return 1.5 * std::cos(2.0 * M_PI * rate / 60.0 * t) + 0.01 * t;
}

} // namespace

TEST(SlidingRespiration, FindsTheRateAndPhaseOfABreathingSignal)
{
  SlidingRespiration respiration(20.0);
  const double rate = 15.0; // 4 s a breath
  double t = 0.0;
  for (; t <= 30.0; t += 0.1)
  {
    respiration.Add(t, Breathing(t, rate));
  }
  const double last = t - 0.1;
  const RespirationEstimate estimate = respiration.Estimate();
  EXPECT_NEAR(estimate.rate, rate, 0.3);
  EXPECT_GT(estimate.confidence, 0.95);
  const double truePhase = std::fmod(last * rate / 60.0, 1.0);
  const double error = std::abs(estimate.phase - truePhase);
  EXPECT_LT(std::min(error, 1.0 - error), 0.03) << estimate.phase << " against " << truePhase;
}

TEST(SlidingRespiration, ForgetsWhatLeftTheWindow)
{
  SlidingRespiration respiration(15.0);
  double t = 0.0;
  for (; t < 30.0; t += 0.1)
  {
    respiration.Add(t, Breathing(t, 12.0));
  }
  for (; t < 50.0; t += 0.1)
  {
    respiration.Add(t, Breathing(t, 24.0));
  }
  EXPECT_NEAR(respiration.Estimate().rate, 24.0, 0.5);
}

TEST(SlidingRespiration, NoiseIsNotConfident)
{
  SlidingRespiration respiration(20.0);
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (double t = 0.0; t < 30.0; t += 0.1)
  {
    respiration.Add(t, noise(random));
  }
  EXPECT_LT(respiration.Estimate().confidence, 0.3);
}

TEST(SlidingRespiration, NeedsSamplesAndAPositiveWindow)
{
  SlidingRespiration respiration(20.0);
  EXPECT_EQ(respiration.Estimate().rate, 0.0);
  respiration.Add(0.0, 1.0);
  respiration.Add(0.0, 2.0); // the same time again is ignored
  EXPECT_EQ(respiration.Estimate().confidence, 0.0);
  EXPECT_THROW(SlidingRespiration(0.0), std::invalid_argument);
}
