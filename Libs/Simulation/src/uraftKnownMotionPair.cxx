#include "uraftKnownMotionPair.h"

#include "uraftFrameWarp.h"
#include "uraftUltrasoundSimulator.h"

#include "itkDiscreteGaussianImageFilter.h"
#include "itkImageRegionIterator.h"
#include "itkRegionOfInterestImageFilter.h"
#include "itkResampleImageFilter.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace uraft
{

KnownMotionPair
MakeKnownMotionPair(const ImageType * frame, const KnownMotionOptions & options, std::uint64_t seed)
{
  const double spacing = frame->GetSpacing()[0];
  KnownMotionPair pair;
  pair.truth = MakeRandomSmoothDisplacement(frame, options.maximumDisplacement * spacing,
                                            options.correlationLength * spacing, seed);
  // fixed(x) = frame(x + u(x)): the moving image is the frame itself, with new speckle noise and another gain.
  pair.fixed = WarpFrame(frame, pair.truth);
  pair.moving = DecorrelateSpeckle(frame, options.speckleDecorrelation, options.gain, seed + 1);
  return pair;
}

itk::ImageRegion<2>
SquareAround(const itk::ImageRegion<2> & area)
{
  const auto side = std::max(area.GetSize(0), area.GetSize(1));
  itk::ImageRegion<2> square;
  for (unsigned d = 0; d < 2; ++d)
  {
    square.SetIndex(d, area.GetIndex(d) - static_cast<itk::IndexValueType>((side - area.GetSize(d)) / 2));
    square.SetSize(d, side);
  }
  return square;
}

itk::ImageRegion<2>
ImagedArea(const std::vector<ImageType::Pointer> & frames)
{
  const auto region = frames.front()->GetLargestPossibleRegion();
  const auto width = region.GetSize(0);
  const auto height = region.GetSize(1);
  std::vector<float> maximum(width * height, 0.0f);
  for (const auto & frame : frames)
  {
    const float * pixels = frame->GetBufferPointer();
    for (size_t i = 0; i < maximum.size(); ++i)
    {
      maximum[i] = std::max(maximum[i], pixels[i]);
    }
  }
  constexpr float dark = 4.0f;
  std::vector<size_t> columns(width, 0), rows(height, 0);
  for (size_t y = 0; y < height; ++y)
  {
    for (size_t x = 0; x < width; ++x)
    {
      if (maximum[y * width + x] > dark)
      {
        ++columns[x];
        ++rows[y];
      }
    }
  }
  auto span = [](const std::vector<size_t> & counts, size_t minimumCount) {
    size_t first = 0;
    while (first < counts.size() && counts[first] < minimumCount)
    {
      ++first;
    }
    size_t last = counts.size();
    while (last > first && counts[last - 1] < minimumCount)
    {
      --last;
    }
    return std::make_pair(first, last);
  };
  auto [x0, x1] = span(columns, std::max<size_t>(2, height / 50));
  auto [y0, y1] = span(rows, std::max<size_t>(2, width / 50));
  // At least 64 pixels (or the whole frame) each way, around the found area's centre.
  auto widen = [](size_t & low, size_t & high, size_t extent) {
    const size_t minimum = std::min<size_t>(64, extent);
    if (high <= low)
    {
      low = 0;
      high = extent;
    }
    if (high - low < minimum)
    {
      const size_t centre = (low + high) / 2;
      low = centre > minimum / 2 ? centre - minimum / 2 : 0;
      low = std::min(low, extent - minimum);
      high = low + minimum;
    }
  };
  widen(x0, x1, width);
  widen(y0, y1, height);
  itk::ImageRegion<2> area;
  area.SetIndex(0, region.GetIndex(0) + static_cast<itk::IndexValueType>(x0));
  area.SetIndex(1, region.GetIndex(1) + static_cast<itk::IndexValueType>(y0));
  area.SetSize(0, x1 - x0);
  area.SetSize(1, y1 - y0);
  return area;
}

ImageType::Pointer
CropAndDownsample(const ImageType * frame, const itk::ImageRegion<2> & area, unsigned size)
{
  itk::ImageRegion<2> inside = area;
  if (!inside.Crop(frame->GetLargestPossibleRegion()))
  {
    throw std::invalid_argument("the area to crop lies outside the frame");
  }
  auto crop = itk::RegionOfInterestImageFilter<ImageType, ImageType>::New();
  crop->SetInput(frame);
  crop->SetRegionOfInterest(inside);
  crop->Update();
  ImageType::Pointer cropped = crop->GetOutput();
  const auto spacing = cropped->GetSpacing();
  const double extent =
    std::max(area.GetSize(0) * spacing[0], area.GetSize(1) * spacing[1]); // physical length of the longer side
  const double newSpacing = std::max(extent / size, std::min(spacing[0], spacing[1]));
  auto smooth = itk::DiscreteGaussianImageFilter<ImageType, ImageType>::New();
  smooth->SetInput(cropped);
  const double sigma = 0.5 * newSpacing; // physical; ~half a new pixel
  smooth->SetVariance(sigma * sigma);
  smooth->SetUseImageSpacing(true);
  auto resample = itk::ResampleImageFilter<ImageType, ImageType>::New();
  resample->SetInput(newSpacing > 1.01 * std::min(spacing[0], spacing[1]) ? smooth->GetOutput() : cropped.GetPointer());
  ImageType::SpacingType outputSpacing;
  outputSpacing.Fill(newSpacing);
  ImageType::SizeType outputSize;
  outputSize[0] = std::max<itk::SizeValueType>(16, std::lround(area.GetSize(0) * spacing[0] / newSpacing));
  outputSize[1] = std::max<itk::SizeValueType>(16, std::lround(area.GetSize(1) * spacing[1] / newSpacing));
  // The first output pixel centre sits half an output pixel in from the area's corner.
  ImageType::PointType corner;
  frame->TransformIndexToPhysicalPoint(area.GetIndex(), corner); // centre of the area's first pixel
  ImageType::PointType origin;
  for (unsigned d = 0; d < 2; ++d)
  {
    origin[d] = corner[d] - 0.5 * spacing[d] + 0.5 * newSpacing; // identity direction of PLUS video frames
  }
  resample->SetOutputSpacing(outputSpacing);
  resample->SetSize(outputSize);
  resample->SetOutputOrigin(origin);
  resample->SetOutputDirection(cropped->GetDirection());
  resample->SetDefaultPixelValue(0.0f);
  resample->Update();
  ImageType::Pointer output = resample->GetOutput();
  output->DisconnectPipeline();
  return output;
}

ImageType::Pointer
DecorrelateSpeckle(const ImageType * image, double sigma, double gain, std::uint64_t seed)
{
  auto noise = ImageType::New();
  noise->CopyInformation(image);
  noise->SetRegions(image->GetLargestPossibleRegion());
  noise->Allocate();
  std::mt19937_64 random(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (itk::ImageRegionIterator<ImageType> it(noise, noise->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(normal(random));
  }
  // Correlated over about a pixel, like speckle; rescaled to unit variance (Gaussian of sigma 0.7 px: variance
  // 1 / (4 pi 0.49)).
  auto smooth = itk::DiscreteGaussianImageFilter<ImageType, ImageType>::New();
  smooth->SetInput(noise);
  smooth->SetVariance(0.49);
  smooth->SetUseImageSpacing(false);
  smooth->Update();
  const double scale = std::sqrt(4.0 * M_PI * 0.49);
  auto output = ImageType::New();
  output->CopyInformation(image);
  output->SetRegions(image->GetLargestPossibleRegion());
  output->Allocate();
  const float * in = image->GetBufferPointer();
  const float * n = smooth->GetOutput()->GetBufferPointer();
  float * out = output->GetBufferPointer();
  const size_t count = image->GetLargestPossibleRegion().GetNumberOfPixels();
  for (size_t i = 0; i < count; ++i)
  {
    const double value = in[i] * std::max(0.0, 1.0 + sigma * scale * n[i]) * gain;
    out[i] = static_cast<float>(std::clamp(value, 0.0, 255.0));
  }
  return output;
}

} // namespace uraft
