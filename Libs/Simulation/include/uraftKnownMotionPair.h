#ifndef uraftKnownMotionPair_h
#define uraftKnownMotionPair_h

#include "uraftImageTypes.h"

#include <cstdint>
#include <vector>

namespace uraft
{

/** A registration with its exact answer: fixed(x) ~ moving(x + truth(x)), the truth on the fixed grid in mm. */
struct KnownMotionPair
{
  ImageType::Pointer fixed;
  ImageType::Pointer moving;
  DisplacementFieldType::Pointer truth;
};

/** How a real frame becomes a KnownMotionPair; lengths in the frame's pixels. */
struct KnownMotionOptions
{
  double maximumDisplacement = 6.0;  ///< largest magnitude of the known field
  double correlationLength = 48.0;   ///< smoothness of the known field
  double speckleDecorrelation = 0.2; ///< standard deviation of the multiplicative noise on the moving image
  double gain = 1.15;                ///< gain change of the moving image
};

/** The frame warped by a known SmoothRandomDeformation is the fixed image; the moving image is the frame itself with
 *  new speckle (DecorrelateSpeckle) and another gain. Deterministic for a seed. */
KnownMotionPair MakeKnownMotionPair(const ImageType * frame, const KnownMotionOptions & options, std::uint64_t seed);

/** Bounding box of a recording's imaged area: the rows and columns where enough pixels of the frames' maximum are
 *  not dark; at least 64 pixels (or the whole frame) each way. */
itk::ImageRegion<2> ImagedArea(const std::vector<ImageType::Pointer> & frames);

/** The square whose side is the longer side of `area`, about the same centre (it may reach outside the frame). */
itk::ImageRegion<2> SquareAround(const itk::ImageRegion<2> & area);

/** `area` of the frame resampled, anti-aliased, to isotropic pixels with `size` of them along its longer side; where
 *  the area reaches outside the frame, the output is 0. Identity direction, as in PLUS video frames. */
ImageType::Pointer CropAndDownsample(const ImageType * frame, const itk::ImageRegion<2> & area, unsigned size);

/** image (1 + sigma n) gain, n unit Gaussian noise correlated over about a pixel like speckle, clamped to 0..255. */
ImageType::Pointer DecorrelateSpeckle(const ImageType * image, double sigma, double gain, std::uint64_t seed);

} // namespace uraft

#endif
