// The running sums that let a streamed compensation analyse a sequence it does not hold: they must give what the
// whole-sequence analysis (the per-pixel FFT, the principal component of all the fields) gives.

#include "uraftFrequencyMapAccumulator.h"
#include "uraftTestFields.h"
#include "uraftRespiratorySignalAccumulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace
{

using namespace uraft;
using test::MakeField;

constexpr double Pi = 3.141592653589793;

/** Every pixel breathes at its own rate and direction, with drift and noise; the last row does not move. */
DisplacementFieldSequence Breathing(std::size_t frames, double frameRate, double jitter, unsigned seed)
{
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  DisplacementFieldSequence sequence;
  double t = 0.0;
  for (std::size_t i = 0; i < frames; ++i)
  {
    auto field = MakeField(12, 9);
    for (unsigned y = 0; y + 1 < 9; ++y)
    {
      for (unsigned x = 0; x < 12; ++x)
      {
        const double rate = (10.0 + 1.7 * x + 0.9 * y) / 60.0;
        const double angle = 0.2 * x - 0.1 * y;
        const double s = std::sin(2.0 * Pi * rate * t + 0.3 * y) + 0.02 * t;
        VectorType u;
        u[0] = static_cast<float>(0.5 + s * std::cos(angle) + noise(random));
        u[1] = static_cast<float>(-1.0 + s * std::sin(angle) + noise(random));
        field->SetPixel({ { x, y } }, u);
      }
    }
    sequence.fields.push_back(field);
    sequence.timestamps.push_back(t);
    t += (1.0 + jitter * uniform(random)) / frameRate;
  }
  return sequence;
}

/** The whole-sequence analysis of one pixel: its series along the main eigenvector of its covariance, resampled
 *  where the time stamps are irregular, and ComputeSpectrum's peak. */
float PixelPeak(const DisplacementFieldSequence & sequence, unsigned x, unsigned y, double rate,
                const SpectrumParameters & parameters)
{
  const std::size_t n = sequence.fields.size();
  std::vector<double> ux(n);
  std::vector<double> uy(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const VectorType u = sequence.fields[i]->GetPixel({ { x, y } });
    ux[i] = u[0];
    uy[i] = u[1];
  }
  const double mx = std::accumulate(ux.begin(), ux.end(), 0.0) / n;
  const double my = std::accumulate(uy.begin(), uy.end(), 0.0) / n;
  double cxx = 0.0, cxy = 0.0, cyy = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    cxx += (ux[i] - mx) * (ux[i] - mx) / n;
    cxy += (ux[i] - mx) * (uy[i] - my) / n;
    cyy += (uy[i] - my) * (uy[i] - my) / n;
  }
  const double lambda = 0.5 * (cxx + cyy) + std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  if (lambda < 1e-6)
  {
    return 0.0f;
  }
  const double norm = std::hypot(cxy, lambda - cxx);
  std::vector<double> series(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    series[i] = (cxy * (ux[i] - mx) + (lambda - cxx) * (uy[i] - my)) / norm;
  }
  if (NeedsUniformResampling(sequence.timestamps, rate))
  {
    series = ResampleUniformly(sequence.timestamps, series, rate);
  }
  const Spectrum spectrum = ComputeSpectrum(series, rate, parameters);
  return spectrum.peakFound ? static_cast<float>(spectrum.peakFrequency) : 0.0f;
}

ImageType::Pointer AccumulatedMap(const DisplacementFieldSequence & sequence, double rate,
                                  const SpectrumParameters & parameters, const std::vector<std::size_t> & order)
{
  FrequencyMapAccumulator accumulator(sequence.fields.front(), sequence.fields.size(), sequence.timestamps, rate,
                                      parameters);
  for (const std::size_t i : order)
  {
    accumulator.Add(i, sequence.fields[i]);
  }
  EXPECT_EQ(accumulator.Stride(), 1u);
  return accumulator.Map();
}

std::vector<std::size_t> Ascending(std::size_t n)
{
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  return order;
}

TEST(FrequencyMapAccumulator, EqualsThePerPixelFFTForUniformAndJitteredTimes)
{
  for (const double jitter : { 0.0, 0.3 })
  {
    for (const bool detrend : { true, false })
    {
      SpectrumParameters parameters;
      parameters.detrend = detrend;
      const auto sequence = Breathing(150, 8.0, jitter, 3);
      const auto map = AccumulatedMap(sequence, 8.0, parameters, Ascending(150));
      for (unsigned y = 0; y < 9; ++y)
      {
        for (unsigned x = 0; x < 12; ++x)
        {
          EXPECT_NEAR(map->GetPixel({ { x, y } }), PixelPeak(sequence, x, y, 8.0, parameters), 2e-5)
            << "pixel " << x << ", " << y << " jitter " << jitter << " detrend " << detrend;
        }
      }
      EXPECT_EQ(map->GetPixel({ { 4, 8 } }), 0.0f) << "no motion, no frequency";
    }
  }
}

TEST(FrequencyMapAccumulator, FieldsInAnyOrderGiveTheSameMap)
{
  const auto sequence = Breathing(100, 10.0, 0.0, 4);
  std::vector<std::size_t> order = Ascending(100);
  const auto ascending = AccumulatedMap(sequence, 10.0, {}, order);
  std::shuffle(order.begin(), order.end(), std::mt19937(9));
  const auto shuffled = AccumulatedMap(sequence, 10.0, {}, order);
  for (unsigned y = 0; y < 9; ++y)
  {
    for (unsigned x = 0; x < 12; ++x)
    {
      EXPECT_NEAR(ascending->GetPixel({ { x, y } }), shuffled->GetPixel({ { x, y } }), 1e-5);
    }
  }
}

TEST(FrequencyMapAccumulator, ALongSequenceKeepsABoundedNumberOfFrequencies)
{
  // 2000 frames at 10 frames/s: the padded FFT has 983 bins in the band; 256 evenly spread frequencies suffice.
  const auto sequence = Breathing(2000, 10.0, 0.0, 5);
  FrequencyMapAccumulator accumulator(sequence.fields.front(), 2000, {}, 10.0);
  for (std::size_t i = 0; i < 2000; ++i)
  {
    accumulator.Add(i, sequence.fields[i]);
  }
  EXPECT_EQ(accumulator.Frequencies(), 256u);
  const auto map = accumulator.Map();
  for (const unsigned x : { 0u, 5u, 11u })
  {
    const double rate = (10.0 + 1.7 * x + 0.9 * 2) / 60.0;
    EXPECT_NEAR(map->GetPixel({ { x, 2 } }), PixelPeak(sequence, x, 2, 10.0, {}), 2e-4) << "pixel " << x;
    EXPECT_NEAR(map->GetPixel({ { x, 2 } }), rate, 1e-3) << "pixel " << x;
  }
}

TEST(FrequencyMapAccumulator, RefusesWhatItCannotAnalyse)
{
  const auto field = MakeField(4, 4);
  EXPECT_THROW(FrequencyMapAccumulator(field, 10, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(FrequencyMapAccumulator(field, 10, { 0.0, 0.1 }, 8.0), std::invalid_argument);
  FrequencyMapAccumulator accumulator(field, 10, {}, 8.0);
  EXPECT_THROW(accumulator.Add(10, field), std::out_of_range);
  EXPECT_THROW(accumulator.Add(0, MakeField(5, 4)), std::invalid_argument);
  FrequencyMapAccumulator tooShort(field, 3, {}, 8.0);
  tooShort.Add(0, field);
  EXPECT_EQ(tooShort.Map()->GetPixel({ { 1, 1 } }), 0.0f);
}

/** u_i(x) = s_i m(x) on 16 x 16 pixels, m varying over the image. */
DisplacementFieldSequence OneMode(const std::vector<double> & s, double & rms)
{
  auto mode = [](unsigned x, unsigned y) {
    VectorType m;
    m[0] = static_cast<float>(0.2 * std::cos(x / 3.0));
    m[1] = static_cast<float>(0.5 + y / 16.0);
    return m;
  };
  double squares = 0.0;
  for (unsigned y = 0; y < 16; ++y)
  {
    for (unsigned x = 0; x < 16; ++x)
    {
      squares += mode(x, y).GetSquaredNorm();
    }
  }
  rms = std::sqrt(squares / 256.0);
  DisplacementFieldSequence sequence;
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    auto field = MakeField(16, 16);
    for (unsigned y = 0; y < 16; ++y)
    {
      for (unsigned x = 0; x < 16; ++x)
      {
        field->SetPixel({ { x, y } }, static_cast<float>(s[i]) * mode(x, y));
      }
    }
    sequence.fields.push_back(field);
  }
  return sequence;
}

TEST(RespiratorySignalAccumulator, BothRoutesGiveTheTimeCourseTimesTheModesRootMeanSquare)
{
  // 300 frames: the frames' Gram matrix; 1100 frames: the pixels' covariance. Either way the first component's
  // score is (s_i - mean s) times the root mean square of the mode, whatever order the fields come in.
  for (const std::size_t frames : { 300u, 1100u })
  {
    std::vector<double> s(frames);
    for (std::size_t i = 0; i < frames; ++i)
    {
      s[i] = std::pow(std::sin(Pi * 15.0 / 60.0 * i / 8.0), 2);
    }
    double rms = 0.0;
    const auto sequence = OneMode(s, rms);
    RespiratorySignalAccumulator accumulator(sequence.fields.front(), frames,
                                             RespiratorySignalMethod::PrincipalComponent);
    EXPECT_EQ(accumulator.SampledPixels(), 256u);
    for (std::size_t i = frames; i-- > 0;)
    {
      accumulator.Add(i, sequence.fields[i]);
    }
    const auto signal = accumulator.Signal();
    const double mean = std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(frames);
    ASSERT_EQ(signal.size(), frames);
    for (std::size_t i = 0; i < frames; i += 37)
    {
      EXPECT_NEAR(signal[i], (s[i] - mean) * rms, 1e-5) << frames << " frames, frame " << i;
    }
  }
}

TEST(RespiratorySignalAccumulator, ALongSequenceIsSampledOnFewerPixels)
{
  const auto field = MakeField(200, 200);
  EXPECT_LE(RespiratorySignalAccumulator(field, 240, RespiratorySignalMethod::PrincipalComponent).SampledPixels(),
            16384u);
  EXPECT_GT(RespiratorySignalAccumulator(field, 240, RespiratorySignalMethod::PrincipalComponent).SampledPixels(),
            8000u);
  EXPECT_LE(RespiratorySignalAccumulator(field, 3000, RespiratorySignalMethod::PrincipalComponent).SampledPixels(),
            512u);
  EXPECT_THROW(RespiratorySignalAccumulator(field, 0, RespiratorySignalMethod::MeanAxial), std::invalid_argument);
  RespiratorySignalAccumulator accumulator(field, 4, RespiratorySignalMethod::MeanAxial);
  EXPECT_THROW(accumulator.Add(4, field), std::out_of_range);
  EXPECT_THROW(accumulator.Add(0, MakeField(20, 200)), std::invalid_argument);
}

} // namespace
