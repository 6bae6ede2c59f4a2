#include "uraftFrequencyMapAccumulator.h"

#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace uraft
{
namespace
{

constexpr double Pi = 3.141592653589793238462643383279502884;
constexpr std::size_t MaximumFrequencies = 256;
constexpr double SumsBudgetBytes = 256.0 * 1024.0 * 1024.0;
constexpr std::size_t PendingFrames = 32; // fields summed at once: one matrix product instead of 32 passes

} // namespace

FrequencyMapAccumulator::FrequencyMapAccumulator(const itk::ImageBase<2> * grid, std::size_t frames,
                                                 const std::vector<double> & timestamps, double sampleRate,
                                                 const SpectrumParameters & parameters, double minimumMotion)
  : m_Frames(frames)
  , m_MinimumVariance(minimumMotion * minimumMotion)
  , m_Detrend(parameters.detrend)
  , m_SampleRate(sampleRate)
{
  std::tie(m_Low, m_High) = RespiratoryBand(sampleRate, parameters); // validates the rate and the band
  if (!timestamps.empty() && timestamps.size() != frames)
  {
    throw std::invalid_argument("the frequency map needs one time stamp per frame");
  }
  m_Geometry = ImageType::New();
  m_Geometry->CopyInformation(grid);
  m_Geometry->SetRegions(grid->GetLargestPossibleRegion());

  // The uniform samples the spectrum is taken of, and what every frame contributes to them.
  m_Contributions.resize(frames);
  std::size_t samples = frames;
  if (!timestamps.empty() && frames >= 2 && NeedsUniformResampling(timestamps, sampleRate))
  {
    // ResampleUniformly's linear interpolation, as weights.
    const double span = timestamps.back() - timestamps.front();
    samples = static_cast<std::size_t>(std::floor(span * sampleRate + 1e-6)) + 1;
    std::size_t j = 0;
    for (std::size_t k = 0; k < samples; ++k)
    {
      const double t = timestamps.front() + static_cast<double>(k) / sampleRate;
      while (j + 2 < frames && timestamps[j + 1] < t)
      {
        ++j;
      }
      const double w = std::clamp((t - timestamps[j]) / (timestamps[j + 1] - timestamps[j]), 0.0, 1.0);
      m_Contributions[j].emplace_back(k, 1.0 - w);
      m_Contributions[j + 1].emplace_back(k, w);
    }
  }
  else
  {
    for (std::size_t i = 0; i < frames; ++i)
    {
      m_Contributions[i].emplace_back(i, 1.0);
    }
  }
  if (frames < 4 || samples < 4 || !(m_Low < m_High))
  {
    return; // no spectrum: the map stays 0
  }

  // The padded FFT's bins that the peak search reads: those in the band and one on each side.
  const std::size_t padded = PaddedLength(samples, parameters.zeroPaddingFactor);
  const double binWidth = 1.0 / (static_cast<double>(padded) * (1.0 / sampleRate)); // as vtkFFT::RFftFreq
  std::vector<double> bins;
  for (std::size_t k = 0; k <= padded / 2; ++k)
  {
    const double f = static_cast<double>(k) * binWidth;
    if (f >= m_Low && f <= m_High)
    {
      if (bins.empty() && k > 0)
      {
        bins.push_back(static_cast<double>(k - 1) * binWidth);
      }
      bins.push_back(f);
      if (k + 1 <= padded / 2 && static_cast<double>(k + 1) * binWidth > m_High)
      {
        bins.push_back(static_cast<double>(k + 1) * binWidth);
      }
    }
  }
  if (bins.size() <= MaximumFrequencies)
  {
    m_Frequencies = bins;
  }
  else
  {
    // A long sequence: its bins are finer than the peak search needs; evenly spread frequencies instead.
    const double step = (m_High - m_Low) / static_cast<double>(MaximumFrequencies - 3);
    for (std::size_t j = 0; j < MaximumFrequencies; ++j)
    {
      m_Frequencies.push_back(m_Low + (static_cast<double>(j) - 1.0) * step);
    }
  }
  if (m_Frequencies.empty())
  {
    return;
  }

  m_Window = HannWindow(samples);
  m_WindowSum = std::accumulate(m_Window.begin(), m_Window.end(), 0.0);
  const double centre = 0.5 * static_cast<double>(samples - 1);
  double centredSquares = 0.0;
  for (std::size_t k = 0; k < samples; ++k)
  {
    centredSquares += (static_cast<double>(k) - centre) * (static_cast<double>(k) - centre);
  }
  for (const double f : m_Frequencies)
  {
    m_AmplitudeScale.push_back((f == 0.0 ? 1.0 : 2.0) / m_WindowSum);
    std::complex<double> transform = 0.0;
    for (std::size_t k = 0; k < samples; ++k)
    {
      transform += m_Window[k] * std::polar(1.0, -2.0 * Pi * f * static_cast<double>(k) / sampleRate);
    }
    std::complex<double> meanTerm = 0.0;
    std::complex<double> slopeTerm = 0.0;
    if (m_Detrend)
    {
      for (std::size_t k = 0; k < samples; ++k)
      {
        const std::complex<double> g =
          m_Window[k] * std::polar(1.0, -2.0 * Pi * f * static_cast<double>(k) / sampleRate) -
          transform * (m_Window[k] / m_WindowSum);
        meanTerm += g;
        slopeTerm += (static_cast<double>(k) - centre) * g;
      }
      meanTerm /= static_cast<double>(samples);
      slopeTerm /= centredSquares;
    }
    m_WindowTransform.push_back(transform);
    m_MeanTerm.push_back(meanTerm);
    m_SlopeTerm.push_back(slopeTerm);
  }

  // The analysed pixels: every one, or a sub-grid where the sums would exceed their budget.
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  auto analysed = [&](std::size_t stride) {
    return ((size[0] + stride - 1) / stride) * ((size[1] + stride - 1) / stride);
  };
  while (16.0 * static_cast<double>(analysed(m_Stride) * m_Frequencies.size()) > SumsBudgetBytes)
  {
    ++m_Stride;
  }
  m_Columns = (size[0] + m_Stride - 1) / m_Stride;
  m_Rows = (size[1] + m_Stride - 1) / m_Stride;
  const auto rows = static_cast<Eigen::Index>(2 * m_Columns * m_Rows);
  const auto columns = static_cast<Eigen::Index>(m_Frequencies.size());
  m_Real = Eigen::MatrixXf::Zero(columns, rows);
  m_Imaginary = Eigen::MatrixXf::Zero(columns, rows);
  m_Moments.assign(5 * m_Columns * m_Rows, 0.0);
  m_Pending.resize(rows, static_cast<Eigen::Index>(PendingFrames));
}

Eigen::RowVectorXcf FrequencyMapAccumulator::Weights(std::size_t index) const
{
  const double centre = 0.5 * static_cast<double>(m_Window.size() - 1);
  Eigen::RowVectorXcf weights(static_cast<Eigen::Index>(m_Frequencies.size()));
  for (std::size_t j = 0; j < m_Frequencies.size(); ++j)
  {
    std::complex<double> sum = 0.0;
    for (const auto & [k, weight] : m_Contributions[index])
    {
      const std::complex<double> e = std::polar(1.0, -2.0 * Pi * m_Frequencies[j] * static_cast<double>(k) / m_SampleRate);
      std::complex<double> c = m_Window[k] * e - m_WindowTransform[j] * (m_Window[k] / m_WindowSum);
      if (m_Detrend)
      {
        c -= m_MeanTerm[j] + (static_cast<double>(k) - centre) * m_SlopeTerm[j];
      }
      sum += weight * c;
    }
    weights(static_cast<Eigen::Index>(j)) = std::complex<float>(sum);
  }
  return weights;
}

void FrequencyMapAccumulator::Add(std::size_t index, const DisplacementFieldType * field)
{
  if (index >= m_Frames)
  {
    throw std::out_of_range("FrequencyMapAccumulator: frame " + std::to_string(index) + " of " +
                            std::to_string(m_Frames));
  }
  if (field->GetLargestPossibleRegion() != m_Geometry->GetLargestPossibleRegion())
  {
    throw std::invalid_argument("the displacement fields of a sequence must share one grid");
  }
  if (m_Real.size() == 0)
  {
    return;
  }
  const auto width = m_Geometry->GetLargestPossibleRegion().GetSize(0);
  const VectorType * buffer = field->GetBufferPointer();
  float * column = m_Pending.col(static_cast<Eigen::Index>(m_PendingFrames.size())).data();
  for (std::size_t y = 0; y < m_Rows; ++y)
  {
    for (std::size_t x = 0; x < m_Columns; ++x)
    {
      const std::size_t j = y * m_Columns + x;
      const VectorType & u = buffer[y * m_Stride * width + x * m_Stride];
      column[2 * j] = u[0];
      column[2 * j + 1] = u[1];
      double * moments = &m_Moments[5 * j];
      moments[0] += u[0];
      moments[1] += u[1];
      moments[2] += static_cast<double>(u[0]) * u[0];
      moments[3] += static_cast<double>(u[0]) * u[1];
      moments[4] += static_cast<double>(u[1]) * u[1];
    }
  }
  m_PendingFrames.push_back(index);
  if (m_PendingFrames.size() == PendingFrames)
  {
    Flush();
  }
}

void FrequencyMapAccumulator::Flush()
{
  if (m_PendingFrames.empty())
  {
    return;
  }
  const auto count = static_cast<Eigen::Index>(m_PendingFrames.size());
  Eigen::MatrixXcf weights(count, static_cast<Eigen::Index>(m_Frequencies.size()));
  for (Eigen::Index i = 0; i < count; ++i)
  {
    weights.row(i) = Weights(m_PendingFrames[static_cast<std::size_t>(i)]);
  }
  m_Real.noalias() += weights.real().transpose() * m_Pending.leftCols(count).transpose();
  m_Imaginary.noalias() += weights.imag().transpose() * m_Pending.leftCols(count).transpose();
  m_PendingFrames.clear();
}

ImageType::Pointer FrequencyMapAccumulator::Map()
{
  auto map = ImageType::New();
  map->CopyInformation(m_Geometry);
  map->SetRegions(m_Geometry->GetLargestPossibleRegion());
  map->Allocate(true);
  if (m_Real.size() == 0)
  {
    return map;
  }
  Flush();

  // Each analysed pixel: its motion's principal direction, the spectrum along it and the band's peak.
  const std::size_t analysed = m_Columns * m_Rows;
  std::vector<float> peaks(analysed, 0.0f);
  const double n = static_cast<double>(m_Frames);
  constexpr itk::SizeValueType Chunk = 1024;
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0, (analysed + Chunk - 1) / Chunk,
    [&](itk::SizeValueType c) {
      Spectrum spectrum;
      spectrum.frequency = m_Frequencies;
      spectrum.amplitude.resize(m_Frequencies.size());
      for (std::size_t j = c * Chunk; j < std::min<std::size_t>(analysed, (c + 1) * Chunk); ++j)
      {
        const double * m = &m_Moments[5 * j];
        const double mx = m[0] / n;
        const double my = m[1] / n;
        const double cxx = m[2] / n - mx * mx;
        const double cxy = m[3] / n - mx * my;
        const double cyy = m[4] / n - my * my;
        // Largest eigenvalue and its eigenvector of [[cxx, cxy], [cxy, cyy]].
        const double gap = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
        const double lambda = 0.5 * (cxx + cyy) + gap;
        if (!(lambda >= m_MinimumVariance) || lambda <= 0.0)
        {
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
        const float * realX = m_Real.col(static_cast<Eigen::Index>(2 * j)).data();
        const float * realY = m_Real.col(static_cast<Eigen::Index>(2 * j + 1)).data();
        const float * imaginaryX = m_Imaginary.col(static_cast<Eigen::Index>(2 * j)).data();
        const float * imaginaryY = m_Imaginary.col(static_cast<Eigen::Index>(2 * j + 1)).data();
        for (std::size_t k = 0; k < m_Frequencies.size(); ++k)
        {
          const double re = ex * realX[k] + ey * realY[k];
          const double im = ex * imaginaryX[k] + ey * imaginaryY[k];
          spectrum.amplitude[k] = m_AmplitudeScale[k] * std::hypot(re, im);
        }
        FindSpectralPeak(spectrum, m_Low, m_High);
        peaks[j] = spectrum.peakFound ? static_cast<float>(spectrum.peakFrequency) : 0.0f;
      }
    },
    nullptr);

  // Every pixel takes its nearest analysed pixel's value.
  const auto size = m_Geometry->GetLargestPossibleRegion().GetSize();
  float * output = map->GetBufferPointer();
  for (std::size_t y = 0; y < size[1]; ++y)
  {
    const std::size_t row = std::min(m_Rows - 1, (y + m_Stride / 2) / m_Stride);
    for (std::size_t x = 0; x < size[0]; ++x)
    {
      output[y * size[0] + x] = peaks[row * m_Columns + std::min(m_Columns - 1, (x + m_Stride / 2) / m_Stride)];
    }
  }
  return map;
}

} // namespace uraft
