#include "uraftRespiratorySpectrum.h"
#include "uraftTestFields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace
{

using namespace uraft;
using test::MakeField;

constexpr double Pi = 3.141592653589793;

std::vector<double> Sine(double rate, double frameRate, std::size_t n, double amplitude = 1.0, double phase = 0.3)
{
  std::vector<double> signal(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    signal[i] = amplitude * std::sin(2.0 * Pi * rate / 60.0 * static_cast<double>(i) / frameRate + phase);
  }
  return signal;
}

TEST(RespiratorySpectrum, DetrendRemovesAStraightLine)
{
  std::vector<double> line(50);
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    line[i] = 3.0 - 0.25 * static_cast<double>(i);
  }
  for (const double value : Detrend(line))
  {
    EXPECT_NEAR(value, 0.0, 1e-12);
  }
}

TEST(RespiratorySpectrum, HannWindowAndPaddedLength)
{
  const auto window = HannWindow(9);
  ASSERT_EQ(window.size(), 9u);
  EXPECT_NEAR(window.front(), 0.0, 1e-12);
  EXPECT_NEAR(window[4], 1.0, 1e-12);
  EXPECT_NEAR(window[2], window[6], 1e-12);
  EXPECT_EQ(PaddedLength(120, 8), 1024u);
  EXPECT_EQ(PaddedLength(128, 8), 1024u);
  EXPECT_EQ(PaddedLength(5, 1), 8u);
  EXPECT_EQ(PrepareSignal(Sine(12, 8, 100)).size(), 1024u);
}

TEST(RespiratorySpectrum, AmplitudesAreTheScaledDFTOfThePreparedSignal)
{
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::vector<double> signal = Sine(13.3, 8.0, 37);
  for (double & value : signal)
  {
    value += noise(random);
  }
  const Spectrum spectrum = ComputeSpectrum(signal, 8.0);
  const std::vector<double> prepared = PrepareSignal(signal);
  const std::vector<double> window = HannWindow(signal.size());
  const double windowSum = std::accumulate(window.begin(), window.end(), 0.0);
  const std::size_t n = prepared.size();
  ASSERT_EQ(spectrum.amplitude.size(), n / 2 + 1);
  ASSERT_EQ(spectrum.frequency.size(), n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k)
  {
    double re = 0.0;
    double im = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      re += prepared[i] * std::cos(2.0 * Pi * static_cast<double>(k * i) / static_cast<double>(n));
      im -= prepared[i] * std::sin(2.0 * Pi * static_cast<double>(k * i) / static_cast<double>(n));
    }
    EXPECT_NEAR(spectrum.amplitude[k], (k == 0 ? 1.0 : 2.0) * std::hypot(re, im) / windowSum, 1e-9) << k;
    EXPECT_NEAR(spectrum.frequency[k], 8.0 * static_cast<double>(k) / static_cast<double>(n), 1e-12) << k;
  }
}

TEST(RespiratorySpectrum, FindsANonIntegerRateBetweenBins)
{
  // 15 s at 8 fps: bins are 4 breaths/min apart, the rate lies between two of them.
  // (A slow rate needs a longer recording: 6.3 breaths/min over 30 s is about three breaths.)
  for (const auto & [rate, frames] : { std::pair{ 6.3, 240 }, { 13.7, 120 }, { 17.1, 120 }, { 25.4, 120 } })
  {
    const Spectrum spectrum = ComputeSpectrum(Sine(rate, 8.0, frames, 2.0), 8.0);
    ASSERT_TRUE(spectrum.peakFound) << rate;
    EXPECT_NEAR(spectrum.Rate(), rate, 0.1) << rate;
    EXPECT_NEAR(spectrum.peakAmplitude, 2.0, 0.3) << rate;
    EXPECT_DOUBLE_EQ(spectrum.frequency.front(), 0.0);
    EXPECT_NEAR(spectrum.frequency.back(), 4.0, 1e-9); // Nyquist
    EXPECT_EQ(spectrum.frequency.size(), spectrum.amplitude.size());
  }
}

TEST(RespiratorySpectrum, LujanBreathingWithOffsetDriftAndNoise)
{
  // Depth of breath sin^6 (pi f t): long rest at exhalation, strong harmonics, plus a drift and noise.
  const double rate = 13.7;
  const double frameRate = 8.0;
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> signal(120);
  for (std::size_t i = 0; i < signal.size(); ++i)
  {
    const double t = static_cast<double>(i) / frameRate;
    signal[i] = 5.0 + 0.04 * t + 2.0 * std::pow(std::sin(Pi * rate / 60.0 * t), 6) + noise(random);
  }
  const Spectrum spectrum = ComputeSpectrum(signal, frameRate);
  ASSERT_TRUE(spectrum.peakFound);
  EXPECT_NEAR(spectrum.Rate(), rate, 0.5);
}

TEST(RespiratorySpectrum, BandIsPhysiologicalAndBelowNyquist)
{
  // A fast component (60 breaths/min) stronger than the respiratory one is outside the band.
  auto signal = Sine(12.0, 8.0, 160, 1.0);
  const auto fast = Sine(60.0, 8.0, 160, 3.0);
  for (std::size_t i = 0; i < signal.size(); ++i)
  {
    signal[i] += fast[i];
  }
  EXPECT_NEAR(ComputeSpectrum(signal, 8.0).Rate(), 12.0, 0.2);

  // At 0.5 frames per second the Nyquist rate is 15 breaths/min: the band's top is clamped below it.
  const auto [low, high] = RespiratoryBand(0.5);
  EXPECT_NEAR(low, 4.0 / 60.0, 1e-12);
  EXPECT_LT(high, 0.25);
  EXPECT_GT(high, 0.24);
  const Spectrum slow = ComputeSpectrum(Sine(9.0, 0.5, 40), 0.5);
  ASSERT_TRUE(slow.peakFound);
  EXPECT_NEAR(slow.Rate(), 9.0, 0.3);
  EXPECT_LE(slow.peakFrequency, slow.bandHigh);

  // At 0.1 frames per second (Nyquist 3 breaths/min) the band is empty: no rate.
  const Spectrum none = ComputeSpectrum(Sine(2.0, 0.1, 40), 0.1);
  EXPECT_FALSE(none.peakFound);
  EXPECT_EQ(none.Rate(), 0.0);
}

TEST(RespiratorySpectrum, DegenerateInputs)
{
  EXPECT_FALSE(ComputeSpectrum({ 1.0, 2.0, 1.0 }, 8.0).peakFound);
  EXPECT_FALSE(ComputeSpectrum(std::vector<double>(64, 2.5), 8.0).peakFound); // constant: no energy
  EXPECT_THROW(ComputeSpectrum(Sine(12, 8, 64), 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeSpectrum(Sine(12, 8, 64), -8.0), std::invalid_argument);
  SpectrumParameters reversed;
  reversed.minimumRate = 30.0;
  reversed.maximumRate = 10.0;
  EXPECT_THROW(ComputeSpectrum(Sine(12, 8, 64), 8.0, reversed), std::invalid_argument);
}

TEST(RespiratorySpectrum, ResampleUniformlyInterpolatesJitteredTimes)
{
  std::vector<double> times;
  std::vector<double> values;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (int i = 0; i < 100; ++i)
  {
    const double t = i / 8.0 + (i > 0 && i < 99 ? jitter(random) : 0.0);
    times.push_back(t);
    values.push_back(2.0 * t + 1.0);
  }
  const auto uniform = ResampleUniformly(times, values, 8.0);
  ASSERT_EQ(uniform.size(), 100u);
  for (std::size_t k = 0; k < uniform.size(); ++k)
  {
    EXPECT_NEAR(uniform[k], 2.0 * k / 8.0 + 1.0, 1e-9);
  }
  EXPECT_THROW(ResampleUniformly({ 0.0, 0.0, 1.0 }, { 1.0, 2.0, 3.0 }, 8.0), std::invalid_argument);
}

/** Fields u_i(x) = s(t_i) m(x) with a spatial mode m mostly axial, growing with depth. */
DisplacementFieldSequence ModeSequence(const std::vector<double> & s)
{
  DisplacementFieldSequence sequence;
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    auto field = MakeField(32, 24);
    for (unsigned y = 0; y < 24; ++y)
    {
      for (unsigned x = 0; x < 32; ++x)
      {
        VectorType u;
        u[0] = static_cast<float>(s[i] * 0.3 * (x / 32.0 - 0.5));
        u[1] = static_cast<float>(s[i] * (0.5 + y / 24.0));
        field->SetPixel({ { x, y } }, u);
      }
    }
    sequence.fields.push_back(field);
    sequence.timestamps.push_back(static_cast<double>(i) / 8.0);
  }
  return sequence;
}

double Correlation(const std::vector<double> & a, const std::vector<double> & b)
{
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / b.size();
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

TEST(RespiratorySignal, PrincipalComponentFollowsTheBreathingWithItsSign)
{
  std::vector<double> s(80);
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    s[i] = std::pow(std::sin(Pi * 13.7 / 60.0 * i / 8.0), 4);
  }
  const auto sequence = ModeSequence(s);
  const auto pca = RespiratorySignal(sequence);
  ASSERT_EQ(pca.size(), s.size());
  EXPECT_GT(Correlation(pca, s), 0.999);
  const auto axial = RespiratorySignal(sequence, RespiratorySignalMethod::MeanAxial);
  EXPECT_GT(Correlation(axial, s), 0.999);
  // Mean axial displacement: s times the mean of 0.5 + y / 24 over the rows.
  EXPECT_NEAR(axial[10], s[10] * (0.5 + 23.0 / 48.0), 1e-5);
  EXPECT_NEAR(ComputeSpectrum(pca, 8.0).Rate(), 13.7, 0.5);

  MetricRegion inner;
  inner.borderMargin = 4;
  EXPECT_GT(Correlation(RespiratorySignal(sequence, RespiratorySignalMethod::PrincipalComponent, inner), s), 0.999);
  EXPECT_THROW(RespiratorySignal(DisplacementFieldSequence{}), std::invalid_argument);
}

TEST(RespiratorySignal, PrincipalComponentOfOneModeIsItsTimeCourseTimesItsRootMeanSquare)
{
  // u_i(x) = s_i m(x) on 100 x 50 pixels (the Gram matrix is summed over several blocks of pixels): the first
  // component's score is (s_i - mean s) times the root mean square of |m| over the pixels.
  const unsigned width = 100;
  const unsigned height = 50;
  std::vector<double> s(40);
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    s[i] = std::pow(std::sin(Pi * 15.0 / 60.0 * i / 8.0), 2);
  }
  auto mode = [&](unsigned x, unsigned y) {
    VectorType m;
    m[0] = static_cast<float>(0.2 * std::cos(x / 7.0));
    m[1] = static_cast<float>(0.5 + y / static_cast<double>(height));
    return m;
  };
  double squares = 0.0;
  for (unsigned y = 0; y < height; ++y)
  {
    for (unsigned x = 0; x < width; ++x)
    {
      squares += mode(x, y).GetSquaredNorm();
    }
  }
  const double rms = std::sqrt(squares / (width * height));
  DisplacementFieldSequence sequence;
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    auto field = MakeField(width, height);
    for (unsigned y = 0; y < height; ++y)
    {
      for (unsigned x = 0; x < width; ++x)
      {
        field->SetPixel({ { x, y } }, static_cast<float>(s[i]) * mode(x, y));
      }
    }
    sequence.fields.push_back(field);
    sequence.timestamps.push_back(static_cast<double>(i) / 8.0);
  }
  const double mean = std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(s.size());
  const auto signal = RespiratorySignal(sequence);
  ASSERT_EQ(signal.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    EXPECT_NEAR(signal[i], (s[i] - mean) * rms, 1e-5) << "frame " << i;
  }
}

TEST(RespiratorySignal, DominantFrequencyMapSeparatesRegionsMovingAtDifferentRates)
{
  // Left half breathes at 12 breaths/min axially, right half at 24 laterally; no motion in the last row.
  DisplacementFieldSequence sequence;
  const std::size_t frames = 120;
  for (std::size_t i = 0; i < frames; ++i)
  {
    const double t = static_cast<double>(i) / 8.0;
    auto field = MakeField(16, 8);
    for (unsigned y = 0; y < 7; ++y)
    {
      for (unsigned x = 0; x < 16; ++x)
      {
        VectorType u(0.0f);
        if (x < 8)
        {
          u[1] = static_cast<float>(1.0 + std::sin(2.0 * Pi * 0.2 * t));
        }
        else
        {
          u[0] = static_cast<float>(0.5 * std::sin(2.0 * Pi * 0.4 * t));
        }
        field->SetPixel({ { x, y } }, u);
      }
    }
    sequence.fields.push_back(field);
    sequence.timestamps.push_back(t);
  }
  const auto map = DominantFrequencyMap(sequence, 8.0);
  EXPECT_NEAR(map->GetPixel({ { 2, 3 } }), 0.2, 0.005);
  EXPECT_NEAR(map->GetPixel({ { 12, 3 } }), 0.4, 0.005);
  EXPECT_EQ(map->GetPixel({ { 5, 7 } }), 0.0f);
  EXPECT_EQ(map->GetSpacing(), sequence.fields[0]->GetSpacing());
}

} // namespace
