#include "uraftDemonsRegistration.h"

#include "uraftImageIO.h"

#include "itkDemonsRegistrationFilter.h"
#include "itkDiffeomorphicDemonsRegistrationFilter.h"
#include "itkHistogramMatchingImageFilter.h"
#include "itkMedianImageFilter.h"
#include "itkMultiResolutionPDEDeformableRegistration.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"
#include "itkSymmetricForcesDemonsRegistrationFilter.h"

#include <algorithm>
#include <stdexcept>

namespace uraft
{

std::string ToString(DemonsVariant variant)
{
  switch (variant)
  {
    case DemonsVariant::Thirion:
      return "demons";
    case DemonsVariant::SymmetricForces:
      return "symmetricDemons";
    case DemonsVariant::Diffeomorphic:
      return "diffeomorphicDemons";
  }
  throw std::invalid_argument("unknown demons variant");
}

DemonsVariant DemonsVariantFromString(std::string_view name)
{
  for (const auto variant : { DemonsVariant::Thirion, DemonsVariant::SymmetricForces, DemonsVariant::Diffeomorphic })
  {
    if (name == ToString(variant))
    {
      return variant;
    }
  }
  throw std::invalid_argument("unknown demons variant \"" + std::string(name) +
                              "\" (expected demons, symmetricDemons or diffeomorphicDemons)");
}

namespace
{

using PDEFilterType = itk::PDEDeformableRegistrationFilter<ImageType, ImageType, DisplacementFieldType>;
using MultiResolutionType = itk::MultiResolutionPDEDeformableRegistration<ImageType, ImageType, DisplacementFieldType, float>;

PDEFilterType::Pointer MakeFilter(const DemonsParameters & p)
{
  switch (p.variant)
  {
    case DemonsVariant::Thirion:
    {
      auto filter = itk::DemonsRegistrationFilter<ImageType, ImageType, DisplacementFieldType>::New();
      filter->SetIntensityDifferenceThreshold(p.intensityDifferenceThreshold);
      return filter.GetPointer();
    }
    case DemonsVariant::SymmetricForces:
    {
      auto filter = itk::SymmetricForcesDemonsRegistrationFilter<ImageType, ImageType, DisplacementFieldType>::New();
      filter->SetIntensityDifferenceThreshold(p.intensityDifferenceThreshold);
      return filter.GetPointer();
    }
    case DemonsVariant::Diffeomorphic:
    {
      using FilterType = itk::DiffeomorphicDemonsRegistrationFilter<ImageType, ImageType, DisplacementFieldType>;
      auto filter = FilterType::New();
      filter->SetMaximumUpdateStepLength(p.maximumUpdateStepLength);
      filter->SetUseGradientType(itk::ESMDemonsRegistrationFunctionEnums::Gradient::Symmetric);
      filter->SetUseFirstOrderExp(false);
      return filter.GetPointer();
    }
  }
  throw std::invalid_argument("unknown demons variant");
}

/** Median, then Gaussian filtering of an image against speckle (sigma in pixels of its grid). */
ImageType::Pointer Despeckle(const ImageType * image, const DemonsParameters & p)
{
  ImageType::Pointer result = const_cast<ImageType *>(image);
  if (p.medianRadius > 0)
  {
    auto median = itk::MedianImageFilter<ImageType, ImageType>::New();
    median->SetInput(result);
    median->SetRadius(p.medianRadius);
    median->Update();
    result = median->GetOutput();
    result->DisconnectPipeline();
  }
  if (p.speckleSmoothingSigma > 0.0)
  {
    auto gaussian = itk::SmoothingRecursiveGaussianImageFilter<ImageType, ImageType>::New();
    gaussian->SetInput(result);
    itk::FixedArray<double, ImageDimension> sigmas;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      sigmas[d] = p.speckleSmoothingSigma * image->GetSpacing()[d];
    }
    gaussian->SetSigmaArray(sigmas);
    gaussian->Update();
    result = gaussian->GetOutput();
    result->DisconnectPipeline();
  }
  return result;
}

/** Reports the multi-resolution filter's progress at every iteration of the level being registered (the filter
 *  itself reports once a level). */
class LevelProgress : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(LevelProgress);
  using Self = LevelProgress;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self)

  MultiResolutionType * multiResolution = nullptr;
  const PDEFilterType * filter = nullptr;
  std::vector<unsigned int> iterations;

  void Execute(itk::Object *, const itk::EventObject & event) override { Report(event); }
  void Execute(const itk::Object *, const itk::EventObject & event) override { Report(event); }

protected:
  LevelProgress() = default;

private:
  void Report(const itk::EventObject & event)
  {
    if (!itk::IterationEvent().CheckEvent(&event) || !multiResolution || !filter)
    {
      return;
    }
    const unsigned int level = multiResolution->GetCurrentLevel();
    if (level >= iterations.size())
    {
      return;
    }
    const double within = std::min(
      1.0, static_cast<double>(filter->GetElapsedIterations()) / std::max(1u, iterations[level]));
    multiResolution->UpdateProgress(static_cast<float>((level + within) / static_cast<double>(iterations.size())));
  }
};

void Validate(const ImageType * fixed, const ImageType * moving, const DemonsParameters & p)
{
  if (!fixed || !moving)
  {
    throw std::invalid_argument("RegisterWithDemons: missing fixed or moving image");
  }
  if (p.iterations.empty())
  {
    throw std::invalid_argument("RegisterWithDemons: at least one pyramid level is needed");
  }
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const auto shrink = 1u << (p.iterations.size() - 1);
  if (p.iterations.size() > 16 || size[0] < 4 * shrink || size[1] < 4 * shrink)
  {
    throw std::invalid_argument("RegisterWithDemons: " + std::to_string(p.iterations.size()) +
                                " pyramid levels are too many for an image of " + std::to_string(size[0]) + " x " +
                                std::to_string(size[1]) + " pixels");
  }
  if (p.fieldSmoothingSigma < 0.0 || p.updateFieldSmoothingSigma < 0.0 || p.maximumUpdateStepLength < 0.0 ||
      p.speckleSmoothingSigma < 0.0)
  {
    throw std::invalid_argument("RegisterWithDemons: smoothing and step lengths must not be negative");
  }
}

} // namespace

DisplacementFieldType::Pointer RegisterWithDemons(const ImageType * fixed, const ImageType * moving,
                                                  const DemonsParameters & p, itk::Command * progressObserver)
{
  Validate(fixed, moving, p);

  // Moving onto the fixed grid, speckle reduction, intensity normalization.
  const ImageType::Pointer fixedSmoothed = Despeckle(WithFinitePixels(fixed), p);
  ImageType::Pointer movingPrepared = Despeckle(ResampleOntoGrid(WithFinitePixels(moving), fixed), p);
  if (p.histogramMatching)
  {
    auto matching = itk::HistogramMatchingImageFilter<ImageType, ImageType>::New();
    matching->SetSourceImage(movingPrepared);
    matching->SetReferenceImage(fixedSmoothed);
    matching->SetNumberOfHistogramLevels(p.histogramLevels);
    matching->SetNumberOfMatchPoints(p.histogramMatchPoints);
    matching->ThresholdAtMeanIntensityOn();
    matching->Update();
    movingPrepared = matching->GetOutput();
    movingPrepared->DisconnectPipeline();
  }

  const PDEFilterType::Pointer filter = MakeFilter(p);
  filter->SetSmoothDisplacementField(p.fieldSmoothingSigma > 0.0);
  filter->SetStandardDeviations(p.fieldSmoothingSigma > 0.0 ? p.fieldSmoothingSigma : 1.0);
  filter->SetSmoothUpdateField(p.updateFieldSmoothingSigma > 0.0);
  filter->SetUpdateFieldStandardDeviations(p.updateFieldSmoothingSigma > 0.0 ? p.updateFieldSmoothingSigma : 1.0);

  auto multiResolution = MultiResolutionType::New();
  multiResolution->SetRegistrationFilter(filter);
  multiResolution->SetNumberOfLevels(static_cast<unsigned int>(p.iterations.size()));
  std::vector<unsigned int> iterations = p.iterations;
  multiResolution->SetNumberOfIterations(iterations.data());
  multiResolution->SetFixedImage(fixedSmoothed);
  multiResolution->SetMovingImage(movingPrepared);
  if (p.initialField)
  {
    multiResolution->SetArbitraryInitialDisplacementField(const_cast<DisplacementFieldType *>(p.initialField.GetPointer()));
  }

  if (progressObserver)
  {
    multiResolution->AddObserver(itk::ProgressEvent(), progressObserver);
    auto levelProgress = LevelProgress::New();
    levelProgress->multiResolution = multiResolution;
    levelProgress->filter = filter;
    levelProgress->iterations = p.iterations;
    filter->AddObserver(itk::IterationEvent(), levelProgress);
  }
  multiResolution->Update();

  DisplacementFieldType::Pointer field = multiResolution->GetOutput();
  field->DisconnectPipeline();
  // The pyramid's arithmetic can leave rounding differences in the geometry: state the fixed grid exactly.
  if (!SameGrid(field, fixed))
  {
    throw std::logic_error("RegisterWithDemons: the field is not on the fixed grid");
  }
  field->CopyInformation(fixed);
  return field;
}

} // namespace uraft
