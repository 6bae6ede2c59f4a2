#include "uraftRespiratorySpectrum.h"

#include "uraftImageIO.h"

#include "itkImageRegionConstIterator.h"
#include "itkMultiThreaderBase.h"

#include <vtkFFT.h>

#include <Eigen/Eigenvalues>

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

/** The spectrum set-up of one signal length: window, frequencies and kissfft's twiddle factors, made once where many
 *  signals of that length are analysed (vtkFFT::RFft recomputes the twiddles on every call, which dominated the
 *  per-pixel map's time). kissfft works in the set-up's scratch memory: one analyser per thread. */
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

/** Linear indices of the region's pixels, on a sub-grid of at most `maximum` pixels. */
std::vector<std::size_t> SamplePixels(const DisplacementFieldType * grid, const MetricRegion & region,
                                      std::size_t maximum)
{
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  const auto start = grid->GetLargestPossibleRegion().GetIndex();
  const std::size_t pixels = size[0] * size[1];
  const auto stride = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(pixels) / maximum)));
  if (region.mask && !SameGrid(region.mask, grid))
  {
    throw std::invalid_argument("the metric region's mask must lie on the fields' grid");
  }
  std::vector<std::size_t> indices;
  const std::size_t m = region.borderMargin;
  for (std::size_t y = m; y + m < size[1]; y += std::max<std::size_t>(1, stride))
  {
    for (std::size_t x = m; x + m < size[0]; x += std::max<std::size_t>(1, stride))
    {
      if (region.mask)
      {
        const MaskImageType::IndexType index{ { start[0] + static_cast<itk::IndexValueType>(x),
                                                start[1] + static_cast<itk::IndexValueType>(y) } };
        if (region.mask->GetPixel(index) == 0)
        {
          continue;
        }
      }
      indices.push_back(y * size[0] + x);
    }
  }
  if (indices.empty())
  {
    throw std::invalid_argument("the metric region holds no pixel");
  }
  return indices;
}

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
  const std::size_t frames = fields.fields.size();
  const std::vector<std::size_t> pixels = SamplePixels(fields.fields.front(), region, 16384);
  const std::size_t p = pixels.size();

  // The axial direction in physical space: the image's second axis.
  const auto direction = fields.fields.front()->GetDirection();
  const double axial[2] = { direction[0][1], direction[1][1] };

  const bool principalComponent = method == RespiratorySignalMethod::PrincipalComponent && frames >= 2;
  std::vector<double> meanAxial(frames, 0.0);
  // The frames x frames Gram matrix of the samples centred over time, summed over blocks of pixels: each block
  // holds every frame's values of its pixels (one column per frame), so it is centred on its own and stays small
  // (a matrix of all the samples, 63 MB for 240 frames, spent more time in fresh pages than in the products).
  constexpr std::size_t BlockPixels = 1024;
  Eigen::MatrixXd block(static_cast<Eigen::Index>(2 * std::min(BlockPixels, p)), static_cast<Eigen::Index>(frames));
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(frames), static_cast<Eigen::Index>(frames));
  for (std::size_t first = 0; first < p; first += BlockPixels)
  {
    const std::size_t count = std::min(BlockPixels, p - first);
    for (std::size_t i = 0; i < frames; ++i)
    {
      const VectorType * buffer = fields.fields[i]->GetBufferPointer();
      double * column = block.col(static_cast<Eigen::Index>(i)).data();
      for (std::size_t j = 0; j < count; ++j)
      {
        const VectorType & u = buffer[pixels[first + j]];
        column[2 * j] = u[0];
        column[2 * j + 1] = u[1];
        meanAxial[i] += (axial[0] * u[0] + axial[1] * u[1]) / static_cast<double>(p);
      }
    }
    if (principalComponent)
    {
      auto samples = block.topRows(static_cast<Eigen::Index>(2 * count));
      const Eigen::VectorXd mean = samples.rowwise().mean();
      samples.colwise() -= mean;
      // Symmetric rank update (half the products of samples^T * samples); the solver reads the lower triangle.
      gram.selfadjointView<Eigen::Lower>().rankUpdate(samples.transpose());
    }
  }
  if (!principalComponent)
  {
    return meanAxial;
  }

  // First principal component through the Gram matrix.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
  if (solver.info() != Eigen::Success)
  {
    throw std::runtime_error("the principal component analysis of the displacement fields failed");
  }
  const Eigen::Index last = static_cast<Eigen::Index>(frames) - 1;
  const double lambda = std::max(0.0, solver.eigenvalues()(last));
  const Eigen::VectorXd v = solver.eigenvectors().col(last);
  // score_i = X_i . loading, loading = X^T v / sqrt(lambda): score = sqrt(lambda) v; per pixel RMS: / sqrt(p).
  std::vector<double> signal(frames);
  double correlation = 0.0;
  const double axialMean = std::accumulate(meanAxial.begin(), meanAxial.end(), 0.0) / static_cast<double>(frames);
  for (std::size_t i = 0; i < frames; ++i)
  {
    signal[i] = std::sqrt(lambda / static_cast<double>(p)) * v(static_cast<Eigen::Index>(i));
    correlation += signal[i] * (meanAxial[i] - axialMean);
  }
  if (correlation < 0.0)
  {
    for (double & value : signal)
    {
      value = -value;
    }
  }
  // The score has zero mean over the frames.
  return signal;
}

ImageType::Pointer DominantFrequencyMap(const DisplacementFieldSequence & fields, double sampleRate,
                                        const SpectrumParameters & parameters, double minimumMotion)
{
  CheckFields(fields);
  RespiratoryBand(sampleRate, parameters); // validates the rate and the band
  const DisplacementFieldType * grid = fields.fields.front();
  auto map = ImageType::New();
  map->CopyInformation(grid);
  map->SetRegions(grid->GetLargestPossibleRegion());
  map->Allocate(true);
  const std::size_t frames = fields.fields.size();
  const std::size_t pixels = grid->GetLargestPossibleRegion().GetNumberOfPixels();
  if (frames < 4)
  {
    return map;
  }
  // Irregular time stamps: resample every pixel's series onto a uniform grid.
  const auto & times = fields.timestamps;
  const bool resample = times.size() == frames && NeedsUniformResampling(times, sampleRate);
  std::vector<const VectorType *> buffers(frames);
  for (std::size_t i = 0; i < frames; ++i)
  {
    buffers[i] = fields.fields[i]->GetBufferPointer();
  }
  float * output = map->GetBufferPointer();
  const double minimumVariance = minimumMotion * minimumMotion;
  // Chunks of pixels, each with its own analyser (and so its own FFT set-up).
  constexpr itk::SizeValueType chunk = 1024;
  const itk::SizeValueType chunks = (pixels + chunk - 1) / chunk;
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0, chunks,
    [&](itk::SizeValueType c) {
      std::unique_ptr<SpectrumAnalyzer> analyzer;
      std::vector<double> series(frames);
      for (itk::SizeValueType j = c * chunk; j < std::min<itk::SizeValueType>(pixels, (c + 1) * chunk); ++j)
      {
        double mx = 0.0;
        double my = 0.0;
        for (std::size_t i = 0; i < frames; ++i)
        {
          mx += buffers[i][j][0];
          my += buffers[i][j][1];
        }
        mx /= static_cast<double>(frames);
        my /= static_cast<double>(frames);
        double cxx = 0.0;
        double cxy = 0.0;
        double cyy = 0.0;
        for (std::size_t i = 0; i < frames; ++i)
        {
          const double dx = buffers[i][j][0] - mx;
          const double dy = buffers[i][j][1] - my;
          cxx += dx * dx;
          cxy += dx * dy;
          cyy += dy * dy;
        }
        cxx /= static_cast<double>(frames);
        cxy /= static_cast<double>(frames);
        cyy /= static_cast<double>(frames);
        // Largest eigenvalue and its eigenvector of [[cxx, cxy], [cxy, cyy]].
        const double trace = cxx + cyy;
        const double gap = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
        const double lambda = 0.5 * trace + gap;
        if (!(lambda >= minimumVariance) || lambda <= 0.0)
        {
          output[j] = 0.0f;
          continue;
        }
        double ex = cxy;
        double ey = lambda - cxx;
        if (std::abs(ex) + std::abs(ey) < 1e-12 * (std::abs(cxx) + std::abs(cyy)))
        {
          ex = lambda - cyy;
          ey = cxy;
        }
        const double norm = std::hypot(ex, ey);
        if (norm > 0.0)
        {
          ex /= norm;
          ey /= norm;
        }
        else
        {
          ex = cxx >= cyy ? 1.0 : 0.0;
          ey = cxx >= cyy ? 0.0 : 1.0;
        }
        series.resize(frames);
        for (std::size_t i = 0; i < frames; ++i)
        {
          series[i] = ex * (buffers[i][j][0] - mx) + ey * (buffers[i][j][1] - my);
        }
        if (resample)
        {
          series = ResampleUniformly(times, series, sampleRate);
        }
        if (!analyzer || analyzer->Length() != series.size())
        {
          analyzer = std::make_unique<SpectrumAnalyzer>(series.size(), sampleRate, parameters);
        }
        const Spectrum spectrum = analyzer->Compute(series);
        output[j] = spectrum.peakFound ? static_cast<float>(spectrum.peakFrequency) : 0.0f;
      }
    },
    nullptr);
  return map;
}

} // namespace uraft
