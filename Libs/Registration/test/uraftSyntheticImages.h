#ifndef uraftSyntheticImages_h
#define uraftSyntheticImages_h

// Synthetic test data for registration: a speckle-like image and a smooth known deformation.

#include "uraftFrameWarp.h"
#include "uraftImageTypes.h"

#include "itkImageRegionIteratorWithIndex.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"

#include <cmath>
#include <random>

namespace uraft::synthetic
{

struct Grid
{
  unsigned int nx = 128;
  unsigned int ny = 112;
  double spacing[2] = { 0.3, 0.3 };
  double origin[2] = { -17.0, 4.5 };
  double degrees = 0.0; ///< rotation of the direction matrix
};

template <typename TImage>
typename TImage::Pointer Allocate(const Grid & grid)
{
  auto image = TImage::New();
  typename TImage::SizeType size = { { grid.nx, grid.ny } };
  image->SetRegions(size);
  image->SetSpacing(grid.spacing);
  image->SetOrigin(grid.origin);
  const double a = grid.degrees * M_PI / 180.0;
  typename TImage::DirectionType direction;
  direction[0][0] = std::cos(a);
  direction[0][1] = -std::sin(a);
  direction[1][0] = std::sin(a);
  direction[1][1] = std::cos(a);
  image->SetDirection(direction);
  image->Allocate();
  return image;
}

/** Ultrasound-like texture in [0, 255]: smoothed random noise (speckle, about 2 pixels across) modulating a few
 *  bright and dark structures on a tissue background. The structures are placed in pixel coordinates. */
inline ImageType::Pointer MakeSpeckleImage(const Grid & grid, unsigned int seed = 7)
{
  auto noise = Allocate<ImageType>(grid);
  std::mt19937 random(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (itk::ImageRegionIterator<ImageType> it(noise, noise->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(normal(random));
  }
  auto smooth = itk::SmoothingRecursiveGaussianImageFilter<ImageType, ImageType>::New();
  smooth->SetInput(noise);
  smooth->SetSigma(1.0 * grid.spacing[0]);
  smooth->Update();
  const ImageType::Pointer speckle = smooth->GetOutput();

  auto image = Allocate<ImageType>(grid);
  const double w = grid.nx;
  const double h = grid.ny;
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const double x = it.GetIndex()[0];
    const double y = it.GetIndex()[1];
    double echo = 0.45 + 0.15 * std::sin(0.09 * x + 0.05 * y);
    auto ellipse = [&](double cx, double cy, double rx, double ry) {
      const double dx = (x - cx * w) / (rx * w);
      const double dy = (y - cy * h) / (ry * h);
      return 1.0 / (1.0 + std::exp(12.0 * (std::sqrt(dx * dx + dy * dy) - 1.0)));
    };
    echo += 0.45 * ellipse(0.30, 0.35, 0.16, 0.10);  // bright organ
    echo -= 0.35 * ellipse(0.65, 0.60, 0.09, 0.09);  // dark vessel
    echo += 0.30 * ellipse(0.55, 0.25, 0.22, 0.04);  // bright interface
    echo -= 0.25 * ellipse(0.30, 0.75, 0.10, 0.14);
    const double s = speckle->GetPixel(it.GetIndex()) * 2.2; // unit variance after smoothing, about
    it.Set(static_cast<float>(std::clamp(255.0 * echo * (1.0 + 0.5 * s), 0.0, 255.0)));
  }
  return image;
}

/** A Gaussian bump: u(p) = amplitude * exp(-|p - centre|^2 / (2 sigma^2)), in mm. */
inline DisplacementFieldType::Pointer MakeBumpField(const itk::ImageBase<2> * grid, const double centre[2],
                                                    const double amplitude[2], double sigma)
{
  auto field = DisplacementFieldType::New();
  field->CopyInformation(grid);
  field->SetRegions(grid->GetLargestPossibleRegion());
  field->Allocate();
  for (itk::ImageRegionIteratorWithIndex<DisplacementFieldType> it(field, field->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    itk::Point<double, 2> p;
    field->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const double r2 = (p[0] - centre[0]) * (p[0] - centre[0]) + (p[1] - centre[1]) * (p[1] - centre[1]);
    const double g = std::exp(-r2 / (2.0 * sigma * sigma));
    VectorType u;
    u[0] = static_cast<float>(amplitude[0] * g);
    u[1] = static_cast<float>(amplitude[1] * g);
    it.Set(u);
  }
  return field;
}

/** out(x) = image(x + u(x)) on the field's grid (uraft::WarpFrame). */
inline ImageType::Pointer Warp(const ImageType * image, const DisplacementFieldType * field)
{
  return WarpFrame(image, field);
}

/** The physical centre of an image's grid. */
inline itk::Point<double, 2> Centre(const itk::ImageBase<2> * grid)
{
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  itk::ContinuousIndex<double, 2> c;
  c[0] = 0.5 * (size[0] - 1.0);
  c[1] = 0.5 * (size[1] - 1.0);
  itk::Point<double, 2> p;
  grid->TransformContinuousIndexToPhysicalPoint(c, p);
  return p;
}

/** A registration case with an exact answer: fixed(x) = moving(x + truth(x)). */
struct BumpCase
{
  ImageType::Pointer fixed;
  ImageType::Pointer moving;
  DisplacementFieldType::Pointer truth;
};

/** moving: speckle texture; truth: a Gaussian bump of `amplitudeMm` (0.8 of it along x, -0.6 along y) near the
 *  centre; fixed = Warp(moving, truth). */
inline BumpCase MakeBumpCase(const Grid & grid, double amplitudeMm = 2.5, double sigmaMm = 7.0)
{
  BumpCase c;
  c.moving = MakeSpeckleImage(grid);
  const auto centre = Centre(c.moving);
  const double centreMm[2] = { centre[0] + 2.0 * grid.spacing[0], centre[1] - 3.0 * grid.spacing[1] };
  const double amplitude[2] = { 0.8 * amplitudeMm, -0.6 * amplitudeMm };
  c.truth = MakeBumpField(c.moving, centreMm, amplitude, sigmaMm);
  c.fixed = Warp(c.moving, c.truth);
  return c;
}

} // namespace uraft::synthetic

#endif
