#ifndef uraftImageSimilarity_h
#define uraftImageSimilarity_h

#include "uraftMetricRegion.h"

#include <array>

namespace uraft
{

/** Normalized cross-correlation (Pearson correlation of the pixel values) of two images on one grid, over the
 *  region, in [-1, 1]; pixels where either value is NaN or infinite are left out. 0 when either image is
 *  constant over the region. Throws std::invalid_argument for images on different grids or a region without a
 *  finite pair. */
double NormalizedCrossCorrelation(const ImageType * a, const ImageType * b, const MetricRegion & region = {});

/** Parameters of the multi-scale structural similarity (Wang, Simoncelli, Bovik 2003). */
struct MSSSIMParameters
{
  /** Scales requested. Each scale halves the image (n pixels give ceil(n / 2)) and the window must fit in the
   *  coarsest, so s scales need min(width, height) > (windowSize - 1) * 2^(s-1): 5 scales need images of at
   *  least 161 pixels. Smaller images use as many scales as fit (4 for 81 to 160 pixels, 3 for 41 to 80, ...,
   *  plain SSIM for 11 to 20), the weights of those scales renormalized to sum to one. */
  unsigned int scales = 5;
  /** Exponents of the scales, finest first (Wang 2003). */
  std::array<double, 5> weights = { 0.0448, 0.2856, 0.3001, 0.2363, 0.1333 };
  unsigned int windowSize = 11; ///< Gaussian window, pixels
  double sigma = 1.5;           ///< of the window, pixels
  double k1 = 0.01;
  double k2 = 0.03;
  /** Dynamic range L of the pixel values; <= 0: from the data, max(a, b) - min(a, b) over both images. */
  double dynamicRange = 0.0;
};

/** Number of scales MultiScaleSSIM uses for an image of this size (0 if it is smaller than the window). */
unsigned int MSSSIMScales(const ImageType::SizeType & size, const MSSSIMParameters & parameters = {});

/** MS-SSIM of two images on one grid, in pixel units (spacing is ignored, as the measure is defined on pixels):
 *  at each scale the images are filtered with the normalized windowSize x windowSize Gaussian over the valid
 *  region (itk::ConvolutionImageFilter); the contrast-structure map cs is averaged at every scale but the
 *  coarsest, where the full SSIM map (luminance times contrast-structure) is averaged instead; between scales
 *  the images are averaged over 2x2 blocks (itk::BinShrinkImageFilter, odd sizes padded by their last row or
 *  column).
 *  MS-SSIM = prod_{j<M} mean(cs_j)^w_j * mean(l_M cs_M)^w_M, with negative means clamped to zero.
 *  1 for identical images. Throws std::invalid_argument for images on different grids or smaller than the
 *  window. */
double MultiScaleSSIM(const ImageType * a, const ImageType * b, const MSSSIMParameters & parameters = {});

} // namespace uraft

#endif
