#ifndef uraftFrequencyMapAccumulator_h
#define uraftFrequencyMapAccumulator_h

#include "uraftImageTypes.h"
#include "uraftRespiratorySpectrum.h"

#include <Eigen/Core>

#include <complex>
#include <cstddef>
#include <vector>

namespace uraft
{

/** The per-pixel dominant frequency of a sequence of displacement fields (DominantFrequencyMap), gathered one field
 *  at a time and in any order, so that a sequence need not be held in memory. The spectrum is linear in the
 *  samples: detrending, the window-weighted mean, the Hann window and the resampling of irregular time stamps are
 *  folded into one complex weight per frame and frequency, and every pixel keeps only the running sums of its
 *  displacement's transform at the frequencies the band's peak search reads (the padded FFT's bins in the band and
 *  one on each side, as ComputeSpectrum; at most 256 frequencies evenly spread over the band where a long sequence
 *  has more bins) and of its temporal covariance. The sums take at most about 256 MB: a larger grid is analysed on
 *  a regular sub-grid and each pixel takes the value of its nearest sub-grid pixel. */
class FrequencyMapAccumulator
{
public:
  /** For `frames` fields on `grid`'s grid sampled at `sampleRate` Hz; `timestamps` (one per frame, or empty for
   *  uniform samples) are resampled uniformly where they are irregular (NeedsUniformResampling). Pixels whose motion
   *  has a standard deviation below `minimumMotion` mm are 0. Throws std::invalid_argument for a non-positive rate,
   *  an invalid band or time stamps of another count. */
  FrequencyMapAccumulator(const itk::ImageBase<2> * grid, std::size_t frames, const std::vector<double> & timestamps,
                          double sampleRate, const SpectrumParameters & parameters = {}, double minimumMotion = 1e-3);

  /** Field `index`, on the grid. */
  void Add(std::size_t index, const DisplacementFieldType * field);

  /** Hz per pixel on the grid, 0 where no peak is found; frames not added count as zero motion. */
  ImageType::Pointer Map();

  /** Pixels between analysed pixels along each axis (1: every pixel). */
  std::size_t Stride() const { return m_Stride; }
  /** Frequencies at which each pixel's transform is kept. */
  std::size_t Frequencies() const { return m_Frequencies.size(); }

private:
  void Flush();

  ImageType::Pointer m_Geometry;
  std::size_t m_Frames;
  double m_Low = 0.0;
  double m_High = 0.0;
  double m_MinimumVariance;
  std::size_t m_Stride = 1;
  std::size_t m_Columns = 0;
  std::size_t m_Rows = 0;
  std::vector<double> m_Frequencies;
  std::vector<double> m_AmplitudeScale; ///< 2 / sum(window), 1 / sum(window) at 0 Hz
  /** The weights of frame `index` at every frequency: a pixel's transform is sum_i weight_i u_i. */
  Eigen::RowVectorXcf Weights(std::size_t index) const;

  bool m_Detrend;
  double m_SampleRate;
  std::vector<double> m_Window; ///< Hann window of the uniform samples
  double m_WindowSum = 0.0;
  /** Per frequency: sum_k w_k e_k, then the sums of g_k and of (k - centre) g_k with g_k the window's transform
   *  weights less the weighted mean's (the terms that the detrending and the mean removal subtract). */
  std::vector<std::complex<double>> m_WindowTransform;
  std::vector<std::complex<double>> m_MeanTerm;
  std::vector<std::complex<double>> m_SlopeTerm;
  /** The uniform samples each frame contributes to, with their interpolation weights (one with weight 1 when the
   *  samples are uniform). */
  std::vector<std::vector<std::pair<std::size_t, double>>> m_Contributions;
  /** Running transform, a row per frequency, columns (x, y) per analysed pixel; real and imaginary parts. */
  Eigen::MatrixXf m_Real;
  Eigen::MatrixXf m_Imaginary;
  /** Per analysed pixel: sums of u_x, u_y, u_x^2, u_x u_y, u_y^2 over the frames. */
  std::vector<double> m_Moments;
  Eigen::MatrixXf m_Pending; ///< fields not yet summed, one column per frame
  std::vector<std::size_t> m_PendingFrames;
};

} // namespace uraft

#endif
