#ifndef uraftVTKNodesTestUtilities_h
#define uraftVTKNodesTestUtilities_h

#include "uraftImageTypes.h"

#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkWarpImageFilter.h"

#include <cmath>
#include <random>

namespace uraft::test
{

/** A grid with non-unit, anisotropic spacing, an offset origin and optionally a rotated direction. */
template <typename TImage>
typename TImage::Pointer MakeGrid(unsigned nx, unsigned ny, double angle = 0.0, itk::IndexValueType start = 0)
{
  auto image = TImage::New();
  typename TImage::RegionType region;
  region.SetIndex({ { start, start } });
  region.SetSize({ { nx, ny } });
  image->SetRegions(region);
  const double spacing[2] = { 0.3, 0.45 };
  image->SetSpacing(spacing);
  const double origin[2] = { -12.5, 7.25 };
  image->SetOrigin(origin);
  typename TImage::DirectionType direction;
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  image->SetDirection(direction);
  image->Allocate();
  return image;
}

/** Smooth blobs plus speckle: an image with structure at several scales. */
inline ImageType::Pointer MakeTestImage(unsigned nx, unsigned ny, double angle = 0.0, unsigned seed = 3)
{
  auto image = MakeGrid<ImageType>(nx, ny, angle);
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> speckle(0.0f, 20.0f);
  itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    const double x = static_cast<double>(index[0]) / nx;
    const double y = static_cast<double>(index[1]) / ny;
    it.Set(static_cast<float>(100.0 + 60.0 * std::sin(7.0 * x) * std::cos(5.0 * y) + 40.0 * std::exp(-30.0 * ((x - 0.4) * (x - 0.4) + (y - 0.6) * (y - 0.6)))) + speckle(random));
  }
  return image;
}

/** A smooth displacement of up to ~`amplitude` mm on the image's grid, varying in both directions. */
inline DisplacementFieldType::Pointer MakeTestField(const ImageType * grid, double amplitude)
{
  auto field = DisplacementFieldType::New();
  field->CopyInformation(grid);
  field->SetRegions(grid->GetLargestPossibleRegion());
  field->Allocate();
  itk::ImageRegionIteratorWithIndex<DisplacementFieldType> it(field, field->GetLargestPossibleRegion());
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  for (; !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    const double x = static_cast<double>(index[0]) / size[0];
    const double y = static_cast<double>(index[1]) / size[1];
    VectorType u;
    u[0] = static_cast<float>(amplitude * 0.6 * std::sin(3.0 * y + 1.0));
    u[1] = static_cast<float>(amplitude * std::cos(2.5 * x) * y);
    it.Set(u);
  }
  return field;
}

inline ImageType::Pointer ITKWarp(const ImageType * image, const DisplacementFieldType * field)
{
  auto warp = itk::WarpImageFilter<ImageType, ImageType, DisplacementFieldType>::New();
  warp->SetInput(image);
  warp->SetDisplacementField(field);
  warp->SetOutputParametersFromImage(field);
  warp->SetInterpolator(itk::LinearInterpolateImageFunction<ImageType, double>::New());
  warp->SetEdgePaddingValue(0.0f);
  warp->Update();
  return warp->GetOutput();
}

} // namespace uraft::test

#endif
