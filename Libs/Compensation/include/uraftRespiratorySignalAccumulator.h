#ifndef uraftRespiratorySignalAccumulator_h
#define uraftRespiratorySignalAccumulator_h

#include "uraftImageTypes.h"
#include "uraftMetricRegion.h"
#include "uraftRespiratorySpectrum.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace uraft
{

/** The respiratory signal of a sequence of displacement fields (RespiratorySignal), gathered one field at a time
 *  and in any order, so that a sequence need not be held in memory: every field is sampled on a sub-grid of the
 *  region's pixels as it comes. Up to 1024 frames the sub-grid holds at most 16384 pixels and 4 M pixel-frames
 *  (every pixel of a 256 x 256 grid at stride 2 for 240 frames, as RespiratorySignal always did), and the principal
 *  component comes from the frames' Gram matrix; beyond, it holds at most 512 pixels, whose 1024 x 1024 covariance
 *  gives the component. The samples so take at most 32 MB up to 1024 frames, and 4 kB a frame after. */
class RespiratorySignalAccumulator
{
public:
  /** For `frames` fields on `grid`'s grid (any image of it; only its geometry is kept), over `region`. Throws
   *  std::invalid_argument for no frame or a region without pixels. */
  RespiratorySignalAccumulator(const itk::ImageBase<2> * grid, std::size_t frames, RespiratorySignalMethod method,
                               const MetricRegion & region = {});

  /** Field `index`, on the grid. */
  void Add(std::size_t index, const DisplacementFieldType * field);

  /** One value per frame, mm, as RespiratorySignal; frames not added count as zero motion. */
  std::vector<double> Signal() const;

  std::size_t SampledPixels() const { return m_Pixels.size(); }

private:
  ImageType::Pointer m_Grid; ///< the fields' geometry, without pixels
  RespiratorySignalMethod m_Method;
  std::vector<std::size_t> m_Pixels;
  double m_Axial[2];
  Eigen::MatrixXf m_Samples; ///< (u_x, u_y) of every sampled pixel, one column per frame
  std::vector<double> m_MeanAxial;
};

} // namespace uraft

#endif
