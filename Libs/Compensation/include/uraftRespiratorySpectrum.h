#ifndef uraftRespiratorySpectrum_h
#define uraftRespiratorySpectrum_h

#include "uraftImageTypes.h"
#include "uraftMetricRegion.h"

#include <cstddef>
#include <vector>

namespace uraft
{

/** Settings of the spectral analysis of respiratory motion. */
struct SpectrumParameters
{
  /** Physiological band searched for the respiratory peak, breaths per minute. The upper limit is clamped to
   *  just below the Nyquist frequency of the sequence. */
  double minimumRate = 4.0;
  double maximumRate = 40.0;
  /** The FFT length is the smallest power of two of at least zeroPaddingFactor x the number of samples
   *  (zero padding interpolates the spectrum; it adds no resolution). */
  unsigned int zeroPaddingFactor = 8;
  /** Remove the least-squares line from the signal before windowing (slow drift, probe motion). */
  bool detrend = true;
};

/** Amplitude spectrum of a real signal and its respiratory peak. */
struct Spectrum
{
  std::vector<double> frequency; ///< Hz, from 0 to the Nyquist frequency
  /** Amplitude of the Hann-windowed signal, scaled by 2 / sum(window), so that a sinusoid of amplitude A
   *  sampled over whole cycles gives a peak of about A (in the signal's unit, mm for displacements). */
  std::vector<double> amplitude;
  double sampleRate = 0.0;    ///< Hz
  double bandLow = 0.0;       ///< Hz, the band the peak was searched in
  double bandHigh = 0.0;      ///< Hz
  bool peakFound = false;     ///< false when the band is empty or the signal carries no energy in it
  std::size_t peakIndex = 0;  ///< bin of the largest local maximum in the band
  double peakFrequency = 0.0; ///< Hz, refined by quadratic interpolation of the log-amplitude around the bin
  double peakAmplitude = 0.0; ///< interpolated amplitude at peakFrequency

  /** Respiration rate in breaths per minute (60 x peakFrequency); 0 when no peak was found. */
  double Rate() const { return peakFound ? 60.0 * peakFrequency : 0.0; }
};

/** The signal less its least-squares straight line (its mean for fewer than 3 samples). */
std::vector<double> Detrend(const std::vector<double> & signal);

/** Symmetric Hann window of n samples, w_i = 0.5 (1 - cos(2 pi i / (n - 1))) (all ones for n < 3). */
std::vector<double> HannWindow(std::size_t n);

/** Smallest power of two >= max(1, factor) x n. */
std::size_t PaddedLength(std::size_t n, unsigned int zeroPaddingFactor);

/** The samples the FFT receives: detrended (if asked), their window-weighted mean removed (so the window leaks no
 *  DC into the band), multiplied by the Hann window and zero-padded to PaddedLength. */
std::vector<double> PrepareSignal(const std::vector<double> & signal, const SpectrumParameters & parameters = {});

/** The band [low, high] in Hz searched for the respiratory peak at this sample rate: the parameters' band with
 *  the upper limit clamped to 0.98 x the Nyquist frequency. low >= high when the band is empty. */
std::pair<double, double> RespiratoryBand(double sampleRate, const SpectrumParameters & parameters = {});

/** Finds the respiratory peak of `spectrum` (frequency and amplitude filled in) in [low, high] Hz: the largest
 *  local maximum of the amplitude in the band (the largest in-band value when there is no local maximum), refined
 *  by fitting a parabola through the logarithms of the amplitudes of the peak bin and its neighbours (exact for
 *  the Gaussian-like main lobe of a Hann window; the plain amplitudes are used where a neighbour is zero). */
void FindSpectralPeak(Spectrum & spectrum, double low, double high);

/** Amplitude spectrum of `signal` sampled at `sampleRate` Hz (PrepareSignal, then VTK's real FFT, vtkFFT::RFft),
 *  with its respiratory peak. Throws std::invalid_argument for a non-positive sample rate. A signal of fewer than
 *  4 samples gives an empty spectrum without a peak. */
Spectrum ComputeSpectrum(const std::vector<double> & signal, double sampleRate,
                         const SpectrumParameters & parameters = {});

/** Values at irregular times resampled linearly onto the uniform grid t_0 + k / sampleRate covering the same
 *  span (PLUS recordings have jittered time stamps and dropped frames). `times` must increase. */
std::vector<double> ResampleUniformly(const std::vector<double> & times, const std::vector<double> & values,
                                      double sampleRate);

/** Whether samples at these times need ResampleUniformly at sampleRate: some step is more than 10 % off 1 /
 *  sampleRate, and the times increase (samples with unordered time stamps are taken as uniform). */
bool NeedsUniformResampling(const std::vector<double> & times, double sampleRate);

/** How a displacement-field sequence is reduced to one respiratory signal. */
enum class RespiratorySignalMethod
{
  /** Score of the first principal component of the fields over time (the dominant spatial mode of the motion),
   *  in mm as the root mean square over the pixels of the displacement along that mode. Sign: positive where the
   *  mean axial displacement is positive. Robust to motion whose direction varies over the image (sliding). */
  PrincipalComponent,
  /** Spatial mean of the axial (image axis 1) component of the displacement, mm. */
  MeanAxial
};

/** The respiratory signal of a field sequence (one value per field), over the region's pixels on a regular sub-grid
 *  (RespiratorySignalAccumulator, which gathers it one field at a time). Throws std::invalid_argument for an empty
 *  sequence or fields on different grids. */
std::vector<double> RespiratorySignal(const DisplacementFieldSequence & fields,
                                      RespiratorySignalMethod method = RespiratorySignalMethod::PrincipalComponent,
                                      const MetricRegion & region = {});

/** Per-pixel dominant frequency (Hz) of the motion: at every pixel, the displacement over time projected on its
 *  principal direction (the main eigenvector of its 2 x 2 temporal covariance), then ComputeSpectrum's peak in
 *  the respiratory band. Pixels whose motion has a standard deviation below `minimumMotion` mm, or without a
 *  peak, are 0. On the fields' grid (FrequencyMapAccumulator, which gathers it one field at a time and analyses
 *  large grids on a sub-grid). The fields' time stamps, where there is one per field, are resampled uniformly where
 *  they are irregular. */
ImageType::Pointer DominantFrequencyMap(const DisplacementFieldSequence & fields, double sampleRate,
                                        const SpectrumParameters & parameters = {}, double minimumMotion = 1e-3);

} // namespace uraft

#endif
