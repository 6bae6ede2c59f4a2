#include "uraftSlidingRespiration.h"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace uraft
{

SlidingRespiration::SlidingRespiration(double windowSeconds, const SpectrumParameters & spectrum)
  : m_WindowSeconds(windowSeconds)
  , m_Spectrum(spectrum)
{
  if (!(windowSeconds > 0.0))
  {
    throw std::invalid_argument("the respiration window must be positive");
  }
}

void
SlidingRespiration::Add(double time, double value)
{
  if (!m_Samples.empty() && !(time > m_Samples.back().first))
  {
    return; // a repeated or earlier time stamp adds nothing to the spectrum
  }
  m_Samples.emplace_back(time, value);
  while (m_Samples.front().first < time - m_WindowSeconds)
  {
    m_Samples.pop_front();
  }
}

RespirationEstimate
SlidingRespiration::Estimate() const
{
  RespirationEstimate estimate;
  if (m_Samples.size() < 8)
  {
    return estimate;
  }
  std::vector<double> times, values;
  for (const auto & [time, value] : m_Samples)
  {
    times.push_back(time);
    values.push_back(value);
  }
  const double span = times.back() - times.front();
  const double sampleRate = static_cast<double>(times.size() - 1) / span;
  const std::vector<double> uniform =
    NeedsUniformResampling(times, sampleRate) ? ResampleUniformly(times, values, sampleRate) : values;
  const Spectrum spectrum = ComputeSpectrum(uniform, sampleRate, m_Spectrum);
  if (!spectrum.peakFound)
  {
    return estimate;
  }
  estimate.rate = spectrum.Rate();

  // value ~ a cos(wt) + b sin(wt) + c + d t = A cos(wt - theta) + trend, by least squares over the window.
  const double omega = 2.0 * M_PI * spectrum.peakFrequency;
  const auto n = static_cast<Eigen::Index>(times.size());
  Eigen::MatrixXd design(n, 4);
  Eigen::VectorXd observed(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const double t = times[static_cast<std::size_t>(i)] - times.back();
    design.row(i) << std::cos(omega * t), std::sin(omega * t), 1.0, t;
    observed(i) = values[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd fit = design.colPivHouseholderQr().solve(observed);
  const Eigen::VectorXd trend = design.rightCols(2) * fit.tail(2);
  const double variance = (observed - trend).squaredNorm();
  const double residual = (observed - design * fit).squaredNorm();
  estimate.confidence = variance > 0.0 ? std::clamp(1.0 - residual / variance, 0.0, 1.0) : 0.0;
  // At the newest sample t = 0: A cos(-theta), so the phase past the maximum is theta / 2 pi.
  const double theta = std::atan2(fit(1), fit(0));
  estimate.phase = std::fmod(-theta / (2.0 * M_PI) + 1.0, 1.0);
  return estimate;
}

} // namespace uraft
