#include "uraftRespiratorySpectrum.h"

#include "uraftFrequencyMapAccumulator.h"
#include "uraftRespiratorySignalAccumulator.h"

#include "uraftImageIO.h"


#include <vtkFFT.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <type_traits>

namespace uraft
{

std::vector<double> Detrend(const std::vector<double> & signal)
{
  const std::size_t n = signal.size();
  std::vector<double> result(signal);
  if (n == 0)
  {
    return result;
  }
  const double mean = std::accumulate(signal.begin(), signal.end(), 0.0) / static_cast<double>(n);
  double slope = 0.0;
  const double centre = 0.5 * static_cast<double>(n - 1);
  if (n >= 3)
  {
    double sxy = 0.0;
    double sxx = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double x = static_cast<double>(i) - centre;
      sxy += x * (signal[i] - mean);
      sxx += x * x;
    }
    slope = sxy / sxx;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    result[i] = signal[i] - mean - slope * (static_cast<double>(i) - centre);
  }
  return result;
}

std::vector<double> HannWindow(std::size_t n)
{
  std::vector<double> window(n, 1.0);
  if (n >= 3)
  {
    vtkFFT::GenerateKernel1D(window.data(), n, vtkFFT::HanningGenerator);
  }
  return window;
}

std::size_t PaddedLength(std::size_t n, unsigned int zeroPaddingFactor)
{
  const std::size_t target = std::max<std::size_t>(1, n) * std::max(1u, zeroPaddingFactor);
  std::size_t length = 1;
  while (length < target)
  {
    length *= 2;
  }
  return length;
}

namespace
{

/** The signal detrended (when asked), less its window-weighted mean, windowed, into `prepared` zero-padded. */
void PrepareWindowed(const std::vector<double> & signal, const std::vector<double> & window, double windowSum,
                     bool detrend, std::vector<double> & prepared)
{
  const std::size_t n = signal.size();
  const std::vector<double> detrended = detrend ? Detrend(signal) : std::vector<double>();
  const std::vector<double> & values = detrend ? detrended : signal;
  double weightedMean = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    weightedMean += window[i] * values[i];
  }
  weightedMean = windowSum > 0.0 ? weightedMean / windowSum : 0.0;
  std::fill(prepared.begin(), prepared.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    prepared[i] = (values[i] - weightedMean) * window[i];
  }
}

} // namespace

std::vector<double> PrepareSignal(const std::vector<double> & signal, const SpectrumParameters & parameters)
{
  const std::vector<double> window = HannWindow(signal.size());
  std::vector<double> prepared(PaddedLength(signal.size(), parameters.zeroPaddingFactor));
  PrepareWindowed(signal, window, std::accumulate(window.begin(), window.end(), 0.0), parameters.detrend, prepared);
  return prepared;
}

std::pair<double, double> RespiratoryBand(double sampleRate, const SpectrumParameters & parameters)
{
  if (!(sampleRate > 0.0))
  {
    throw std::invalid_argument("the sample rate must be positive");
  }
  if (!(parameters.minimumRate >= 0.0) || !(parameters.maximumRate > parameters.minimumRate))
  {
    throw std::invalid_argument("the respiratory band must satisfy 0 <= minimum rate < maximum rate");
  }
  const double nyquist = 0.5 * sampleRate;
  return { parameters.minimumRate / 60.0, std::min(parameters.maximumRate / 60.0, 0.98 * nyquist) };
}

void FindSpectralPeak(Spectrum & spectrum, double low, double high)
{
  spectrum.bandLow = low;
  spectrum.bandHigh = high;
  spectrum.peakFound = false;
  spectrum.peakIndex = 0;
  spectrum.peakFrequency = 0.0;
  spectrum.peakAmplitude = 0.0;
  const auto & f = spectrum.frequency;
  const auto & a = spectrum.amplitude;
  const std::size_t n = std::min(f.size(), a.size());
  if (n < 3 || !(low < high))
  {
    return;
  }
  std::size_t best = n;
  std::size_t bestAny = n;
  for (std::size_t k = 0; k < n; ++k)
  {
    if (f[k] < low || f[k] > high)
    {
      continue;
    }
    if (bestAny == n || a[k] > a[bestAny])
    {
      bestAny = k;
    }
    const bool localMaximum = k > 0 && k + 1 < n && a[k] >= a[k - 1] && a[k] > a[k + 1];
    if (localMaximum && (best == n || a[k] > a[best]))
    {
      best = k;
    }
  }
  if (best == n)
  {
    best = bestAny;
  }
  if (best == n || !(a[best] > 0.0))
  {
    return;
  }
  spectrum.peakFound = true;
  spectrum.peakIndex = best;
  spectrum.peakFrequency = f[best];
  spectrum.peakAmplitude = a[best];
  if (best == 0 || best + 1 >= n)
  {
    return;
  }
  // Quadratic interpolation through three bins: on log-amplitudes (Gaussian fit) when all are positive.
  double y0 = a[best - 1];
  double y1 = a[best];
  double y2 = a[best + 1];
  const bool logarithmic = y0 > 0.0 && y2 > 0.0;
  if (logarithmic)
  {
    y0 = std::log(y0);
    y1 = std::log(y1);
    y2 = std::log(y2);
  }
  const double denominator = y0 - 2.0 * y1 + y2;
  if (!(denominator < 0.0))
  {
    return; // not a strict maximum: keep the bin
  }
  const double delta = std::clamp(0.5 * (y0 - y2) / denominator, -0.5, 0.5);
  const double binWidth = f[best + 1] - f[best];
  spectrum.peakFrequency = f[best] + delta * binWidth;
  const double peak = y1 - 0.25 * (y0 - y2) * delta;
  spectrum.peakAmplitude = logarithmic ? std::exp(peak) : peak;
}

namespace
{

/** The spectrum set-up of one signal length: window, frequencies and kissfft's twiddle factors (vtkFFT::RFft
 *  recomputes the twiddles on every call). kissfft works in the set-up's scratch memory: one analyser per thread. */
class SpectrumAnalyzer
{
public:
  SpectrumAnalyzer(std::size_t length, double sampleRate, const SpectrumParameters & parameters)
    : m_Length(length)
    , m_SampleRate(sampleRate)
    , m_Detrend(parameters.detrend)
    , m_Window(HannWindow(length))
    , m_WindowSum(std::accumulate(m_Window.begin(), m_Window.end(), 0.0))
    , m_Prepared(PaddedLength(length, parameters.zeroPaddingFactor))
    , m_Transform(m_Prepared.size() / 2 + 1)
  {
    std::tie(m_Low, m_High) = RespiratoryBand(sampleRate, parameters);
    if (length >= 4)
    {
      m_Setup = kiss_fftr_alloc(static_cast<int>(m_Prepared.size()), 0, nullptr, nullptr);
      if (!m_Setup)
      {
        throw std::runtime_error("the FFT of the respiratory signal could not be set up");
      }
      m_Frequency = vtkFFT::RFftFreq(static_cast<int>(m_Prepared.size()), 1.0 / sampleRate);
      m_Frequency.resize(m_Transform.size());
    }
  }
  ~SpectrumAnalyzer() { kiss_fftr_free(m_Setup); }
  SpectrumAnalyzer(const SpectrumAnalyzer &) = delete;
  SpectrumAnalyzer & operator=(const SpectrumAnalyzer &) = delete;

  std::size_t Length() const { return m_Length; }

  Spectrum Compute(const std::vector<double> & signal)
  {
    Spectrum spectrum;
    spectrum.sampleRate = m_SampleRate;
    spectrum.bandLow = m_Low;
    spectrum.bandHigh = m_High;
    if (signal.size() != m_Length || !m_Setup)
    {
      return spectrum;
    }
    PrepareWindowed(signal, m_Window, m_WindowSum, m_Detrend, m_Prepared);
    static_assert(std::is_same_v<kiss_fft_scalar, double>, "VTK's kissfft computes in double");
    kiss_fftr(m_Setup, m_Prepared.data(), m_Transform.data());
    spectrum.frequency = m_Frequency;
    spectrum.amplitude.resize(m_Transform.size());
    for (std::size_t k = 0; k < m_Transform.size(); ++k)
    {
      spectrum.amplitude[k] = (k == 0 ? 1.0 : 2.0) * vtkFFT::Abs(m_Transform[k]) / m_WindowSum;
    }
    FindSpectralPeak(spectrum, m_Low, m_High);
    return spectrum;
  }

private:
  std::size_t m_Length;
  double m_SampleRate;
  bool m_Detrend;
  std::vector<double> m_Window;
  double m_WindowSum;
  std::vector<double> m_Prepared;
  std::vector<vtkFFT::ComplexNumber> m_Transform;
  std::vector<double> m_Frequency;
  double m_Low = 0.0;
  double m_High = 0.0;
  kiss_fftr_cfg m_Setup = nullptr;
};

} // namespace

Spectrum ComputeSpectrum(const std::vector<double> & signal, double sampleRate, const SpectrumParameters & parameters)
{
  SpectrumAnalyzer analyzer(signal.size(), sampleRate, parameters);
  return analyzer.Compute(signal);
}

std::vector<double> ResampleUniformly(const std::vector<double> & times, const std::vector<double> & values,
                                      double sampleRate)
{
  if (times.size() != values.size())
  {
    throw std::invalid_argument("ResampleUniformly: as many times as values are needed");
  }
  if (!(sampleRate > 0.0))
  {
    throw std::invalid_argument("the sample rate must be positive");
  }
  if (times.size() < 2)
  {
    return values;
  }
  for (std::size_t i = 1; i < times.size(); ++i)
  {
    if (!(times[i] > times[i - 1]))
    {
      throw std::invalid_argument("time stamps must increase");
    }
  }
  const double span = times.back() - times.front();
  const auto count = static_cast<std::size_t>(std::floor(span * sampleRate + 1e-6)) + 1;
  std::vector<double> result(count);
  std::size_t j = 0;
  for (std::size_t k = 0; k < count; ++k)
  {
    const double t = times.front() + static_cast<double>(k) / sampleRate;
    while (j + 2 < times.size() && times[j + 1] < t)
    {
      ++j;
    }
    const double w = std::clamp((t - times[j]) / (times[j + 1] - times[j]), 0.0, 1.0);
    result[k] = (1.0 - w) * values[j] + w * values[j + 1];
  }
  return result;
}

bool NeedsUniformResampling(const std::vector<double> & times, double sampleRate)
{
  bool irregular = false;
  bool increasing = true;
  for (std::size_t i = 1; i < times.size(); ++i)
  {
    irregular = irregular || std::abs((times[i] - times[i - 1]) * sampleRate - 1.0) > 0.1;
    increasing = increasing && times[i] > times[i - 1];
  }
  return irregular && increasing;
}

namespace
{

void CheckFields(const DisplacementFieldSequence & fields)
{
  if (fields.fields.empty())
  {
    throw std::invalid_argument("the displacement-field sequence is empty");
  }
  for (const auto & field : fields.fields)
  {
    if (!field || !SameGrid(field, fields.fields.front()))
    {
      throw std::invalid_argument("the displacement fields of a sequence must share one grid");
    }
  }
}

} // namespace

std::vector<double> RespiratorySignal(const DisplacementFieldSequence & fields, RespiratorySignalMethod method,
                                      const MetricRegion & region)
{
  CheckFields(fields);
  RespiratorySignalAccumulator accumulator(fields.fields.front(), fields.fields.size(), method, region);
  for (std::size_t i = 0; i < fields.fields.size(); ++i)
  {
    accumulator.Add(i, fields.fields[i]);
  }
  return accumulator.Signal();
}

ImageType::Pointer DominantFrequencyMap(const DisplacementFieldSequence & fields, double sampleRate,
                                        const SpectrumParameters & parameters, double minimumMotion)
{
  CheckFields(fields);
  const std::size_t frames = fields.fields.size();
  const bool timed = fields.timestamps.size() == frames;
  FrequencyMapAccumulator accumulator(fields.fields.front(), frames, timed ? fields.timestamps : std::vector<double>(),
                                      sampleRate, parameters, minimumMotion);
  for (std::size_t i = 0; i < frames; ++i)
  {
    accumulator.Add(i, fields.fields[i]);
  }
  return accumulator.Map();
}

} // namespace uraft
