#ifndef uraftSlidingRespiration_h
#define uraftSlidingRespiration_h

#include "uraftRespiratorySpectrum.h"

#include <deque>
#include <utility>

namespace uraft
{

/** The breathing of the last seconds of a live respiratory signal. */
struct RespirationEstimate
{
  double rate = 0.0;       ///< breaths/min; 0 while not measurable
  double phase = 0.0;      ///< in [0, 1): 0 at the signal's maximum, 0.5 at its minimum, at the newest sample
  double confidence = 0.0; ///< in [0, 1]: the share of the window's variance that a sinusoid at the rate explains
};

/** The respiratory rate, phase and confidence of a signal over a sliding window of time: the spectrum of the window
 *  (ComputeSpectrum, resampled uniformly) gives the rate, and a least-squares sinusoid at that rate the phase and how
 *  much of the signal it explains. */
class SlidingRespiration
{
public:
  explicit SlidingRespiration(double windowSeconds, const SpectrumParameters & spectrum = {});

  /** A sample at `time` (s, increasing); samples older than the window are forgotten. */
  void Add(double time, double value);
  RespirationEstimate Estimate() const;

private:
  double m_WindowSeconds;
  SpectrumParameters m_Spectrum;
  std::deque<std::pair<double, double>> m_Samples;
};

} // namespace uraft

#endif
