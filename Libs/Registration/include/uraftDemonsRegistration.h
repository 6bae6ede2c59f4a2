#ifndef uraftDemonsRegistration_h
#define uraftDemonsRegistration_h

#include "uraftImageTypes.h"

#include "itkCommand.h"

#include <string>
#include <string_view>
#include <vector>

namespace uraft
{

/** The classical demons baselines of ITK's PDEDeformableRegistration module. */
enum class DemonsVariant
{
  Thirion,         ///< itk::DemonsRegistrationFilter (Thirion's demons, fixed-image gradient)
  SymmetricForces, ///< itk::SymmetricForcesDemonsRegistrationFilter (mean of both images' gradients)
  Diffeomorphic    ///< itk::DiffeomorphicDemonsRegistrationFilter (Vercauteren et al., ESM symmetric forces)
};

/** "demons", "symmetricDemons", "diffeomorphicDemons": the names the command-line modules use. */
std::string ToString(DemonsVariant variant);
/** Inverse of ToString; throws std::invalid_argument for another name. */
DemonsVariant DemonsVariantFromString(std::string_view name);

/** Settings of RegisterWithDemons. Every length is in pixels: smoothing of the images in pixels of the input
 *  grid, smoothing and step lengths of the field in pixels of the current pyramid level (so they regularize
 *  equally at every level, as ITK's filters do). The field itself is always in mm. The defaults suit speckled
 *  2-D ultrasound of 100-500 pixels a side with motions of up to about ten pixels. */
struct DemonsParameters
{
  DemonsVariant variant = DemonsVariant::Diffeomorphic;

  /** Iterations per pyramid level, coarsest first; the number of entries is the number of levels (each level
   *  halves the previous one). */
  std::vector<unsigned int> iterations = { 50, 30, 20 };

  /** Gaussian smoothing of the displacement field after every iteration (elastic regularization), pixels;
   *  0 turns it off. */
  double fieldSmoothingSigma = 2.0;
  /** Gaussian smoothing of each update field (fluid regularization), pixels; 0 turns it off. */
  double updateFieldSmoothingSigma = 0.0;
  /** Largest update per iteration (Diffeomorphic only), pixels; 0 means no limit. */
  double maximumUpdateStepLength = 1.0;
  /** Pixels whose intensities differ by less than this do not drive the registration (Thirion and
   *  SymmetricForces). */
  double intensityDifferenceThreshold = 0.001;

  /** Gaussian pre-smoothing of both images against speckle, sigma in pixels; 0 turns it off. */
  double speckleSmoothingSigma = 1.0;
  /** Median pre-filtering of both images (before the Gaussian), radius in pixels; 0 turns it off. */
  unsigned int medianRadius = 0;

  /** Maps the moving image's histogram onto the fixed one's first (itk::HistogramMatchingImageFilter), which
   *  makes the demons forces insensitive to gain changes between frames. */
  bool histogramMatching = true;
  unsigned int histogramLevels = 256;
  unsigned int histogramMatchPoints = 15;

  /** Optional initial field (mm, ITK convention), on any grid: smoothed and resampled onto the coarsest
   *  level by itk::MultiResolutionPDEDeformableRegistration. */
  DisplacementFieldType::ConstPointer initialField;
};

/** Registers `moving` to `fixed` with multi-resolution demons (itk::MultiResolutionPDEDeformableRegistration).
 *  The moving image is resampled onto the fixed grid first when it lies on another one (ResampleOntoGrid), then
 *  both are pre-smoothed and the moving histogram is matched to the fixed one.
 *  Returns the displacement field on the fixed grid, in mm: fixed(x) ~ moving(x + u(x)), as itk::WarpImageFilter
 *  applies it. `progressObserver`, if given, receives itk::ProgressEvent from the multi-resolution filter (the
 *  caller, an itk::ProcessObject whose GetProgress() runs from 0 to 1 over levels and iterations).
 *  Throws std::invalid_argument for bad parameters, itk::ExceptionObject from ITK. */
DisplacementFieldType::Pointer RegisterWithDemons(const ImageType * fixed, const ImageType * moving,
                                                  const DemonsParameters & parameters = {},
                                                  itk::Command * progressObserver = nullptr);

} // namespace uraft

#endif
