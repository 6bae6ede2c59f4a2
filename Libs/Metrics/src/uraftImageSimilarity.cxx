#include "uraftImageSimilarity.h"

#include "uraftMetricRegionInternal.h"

#include "itkBinShrinkImageFilter.h"
#include "itkCastImageFilter.h"
#include "itkConvolutionImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMultiplyImageFilter.h"
#include "itkZeroFluxNeumannPadImageFilter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace uraft
{

double NormalizedCrossCorrelation(const ImageType * a, const ImageType * b, const MetricRegion & region)
{
  detail::RequireSameGrid(a, b, "NormalizedCrossCorrelation");
  const auto evaluated = detail::EvaluatedRegion(a, region);
  const auto counted = [&](const itk::ImageRegionConstIteratorWithIndex<ImageType> & it) {
    return detail::Inside(region, it.GetIndex()) && std::isfinite(it.Get()) &&
           std::isfinite(b->GetPixel(it.GetIndex()));
  };
  // Two passes (means, then centred sums) for accuracy.
  double sumA = 0.0;
  double sumB = 0.0;
  std::size_t n = 0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(a, evaluated); !it.IsAtEnd(); ++it)
  {
    if (counted(it))
    {
      sumA += it.Get();
      sumB += b->GetPixel(it.GetIndex());
      ++n;
    }
  }
  if (n == 0)
  {
    throw std::invalid_argument("NormalizedCrossCorrelation: the region holds no pixel with finite values");
  }
  const double meanA = sumA / static_cast<double>(n);
  const double meanB = sumB / static_cast<double>(n);
  double ab = 0.0;
  double aa = 0.0;
  double bb = 0.0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(a, evaluated); !it.IsAtEnd(); ++it)
  {
    if (counted(it))
    {
      const double da = it.Get() - meanA;
      const double db = b->GetPixel(it.GetIndex()) - meanB;
      ab += da * db;
      aa += da * da;
      bb += db * db;
    }
  }
  if (aa <= 0.0 || bb <= 0.0)
  {
    return 0.0;
  }
  return std::clamp(ab / std::sqrt(aa * bb), -1.0, 1.0);
}

namespace
{

using RealImageType = itk::Image<double, ImageDimension>;

/** A copy on a plain pixel grid (unit spacing, zero origin, identity direction): SSIM is defined on pixels. */
RealImageType::Pointer OnPixelGrid(const ImageType * image)
{
  auto cast = itk::CastImageFilter<ImageType, RealImageType>::New();
  cast->SetInput(image);
  cast->Update();
  RealImageType::Pointer result = cast->GetOutput();
  result->DisconnectPipeline();
  RealImageType::SpacingType spacing;
  spacing.Fill(1.0);
  result->SetSpacing(spacing);
  result->SetOrigin(RealImageType::PointType());
  RealImageType::DirectionType direction;
  direction.SetIdentity();
  result->SetDirection(direction);
  return result;
}

RealImageType::Pointer GaussianWindow(unsigned int size, double sigma)
{
  auto window = RealImageType::New();
  RealImageType::SizeType windowSize;
  windowSize.Fill(size);
  window->SetRegions(windowSize);
  window->Allocate();
  const double centre = 0.5 * (size - 1);
  double sum = 0.0;
  for (itk::ImageRegionIteratorWithIndex<RealImageType> it(window, window->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const double dx = it.GetIndex()[0] - centre;
    const double dy = it.GetIndex()[1] - centre;
    const double value = std::exp(-(dx * dx + dy * dy) / (2.0 * sigma * sigma));
    it.Set(value);
    sum += value;
  }
  for (itk::ImageRegionIterator<RealImageType> it(window, window->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(it.Get() / sum);
  }
  return window;
}

/** The image filtered with the window over the valid region (no padding). */
RealImageType::Pointer Filter(const RealImageType * image, const RealImageType * window)
{
  auto convolution = itk::ConvolutionImageFilter<RealImageType, RealImageType, RealImageType>::New();
  convolution->SetInput(image);
  convolution->SetKernelImage(window);
  convolution->NormalizeOff();
  convolution->SetOutputRegionModeToValid();
  convolution->Update();
  RealImageType::Pointer result = convolution->GetOutput();
  result->DisconnectPipeline();
  return result;
}

RealImageType::Pointer Product(const RealImageType * a, const RealImageType * b)
{
  auto multiply = itk::MultiplyImageFilter<RealImageType, RealImageType, RealImageType>::New();
  multiply->SetInput1(a);
  multiply->SetInput2(b);
  multiply->Update();
  RealImageType::Pointer result = multiply->GetOutput();
  result->DisconnectPipeline();
  return result;
}

/** 2x2 block averages; an odd size is first padded by repeating its last row or column, so that n pixels give
 *  ceil(n / 2) (as in the reference implementations). */
RealImageType::Pointer Halve(const RealImageType * image)
{
  RealImageType::SizeType padding;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    padding[d] = image->GetLargestPossibleRegion().GetSize(d) % 2;
  }
  auto pad = itk::ZeroFluxNeumannPadImageFilter<RealImageType, RealImageType>::New();
  pad->SetInput(image);
  pad->SetPadUpperBound(padding);
  auto shrink = itk::BinShrinkImageFilter<RealImageType, RealImageType>::New();
  shrink->SetInput(pad->GetOutput());
  shrink->SetShrinkFactors(2);
  shrink->Update();
  RealImageType::Pointer result = shrink->GetOutput();
  // Back to a plain pixel grid starting at index 0.
  auto plain = RealImageType::New();
  plain->SetRegions(result->GetLargestPossibleRegion().GetSize());
  plain->Allocate();
  itk::ImageRegionConstIterator<RealImageType> in(result, result->GetLargestPossibleRegion());
  itk::ImageRegionIterator<RealImageType> out(plain, plain->GetBufferedRegion());
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    out.Set(in.Get());
  }
  return plain;
}

struct ScaleTerms
{
  double contrastStructure;
  double ssim;
};

ScaleTerms SSIMTerms(const RealImageType * a, const RealImageType * b, const RealImageType * window, double c1,
                     double c2)
{
  const auto muA = Filter(a, window);
  const auto muB = Filter(b, window);
  const auto aa = Filter(Product(a, a), window);
  const auto bb = Filter(Product(b, b), window);
  const auto ab = Filter(Product(a, b), window);
  itk::ImageRegionConstIterator<RealImageType> itMuA(muA, muA->GetBufferedRegion());
  itk::ImageRegionConstIterator<RealImageType> itMuB(muB, muB->GetBufferedRegion());
  itk::ImageRegionConstIterator<RealImageType> itAA(aa, aa->GetBufferedRegion());
  itk::ImageRegionConstIterator<RealImageType> itBB(bb, bb->GetBufferedRegion());
  itk::ImageRegionConstIterator<RealImageType> itAB(ab, ab->GetBufferedRegion());
  double sumCS = 0.0;
  double sumSSIM = 0.0;
  std::size_t n = 0;
  for (; !itMuA.IsAtEnd(); ++itMuA, ++itMuB, ++itAA, ++itBB, ++itAB, ++n)
  {
    const double ma = itMuA.Get();
    const double mb = itMuB.Get();
    const double varA = std::max(0.0, itAA.Get() - ma * ma);
    const double varB = std::max(0.0, itBB.Get() - mb * mb);
    const double covariance = itAB.Get() - ma * mb;
    const double cs = (2.0 * covariance + c2) / (varA + varB + c2);
    const double luminance = (2.0 * ma * mb + c1) / (ma * ma + mb * mb + c1);
    sumCS += cs;
    sumSSIM += luminance * cs;
  }
  return { sumCS / static_cast<double>(n), sumSSIM / static_cast<double>(n) };
}

} // namespace

unsigned int MSSSIMScales(const ImageType::SizeType & size, const MSSSIMParameters & parameters)
{
  const auto smallest = static_cast<double>(std::min(size[0], size[1]));
  const unsigned int requested = std::min<unsigned int>(parameters.scales, parameters.weights.size());
  unsigned int scales = 0;
  if (smallest < parameters.windowSize)
  {
    return 0;
  }
  scales = 1;
  while (scales < requested && smallest > (parameters.windowSize - 1.0) * std::pow(2.0, scales))
  {
    ++scales;
  }
  return scales;
}

double MultiScaleSSIM(const ImageType * a, const ImageType * b, const MSSSIMParameters & parameters)
{
  detail::RequireSameGrid(a, b, "MultiScaleSSIM");
  if (parameters.windowSize < 1 || parameters.sigma <= 0.0)
  {
    throw std::invalid_argument("MultiScaleSSIM: the window needs a positive size and sigma");
  }
  const auto size = a->GetLargestPossibleRegion().GetSize();
  const unsigned int scales = MSSSIMScales(size, parameters);
  if (scales == 0)
  {
    throw std::invalid_argument("MultiScaleSSIM: the images (" + std::to_string(size[0]) + " x " +
                                std::to_string(size[1]) + " pixels) are smaller than the " +
                                std::to_string(parameters.windowSize) + "-pixel window");
  }

  RealImageType::Pointer x = OnPixelGrid(a);
  RealImageType::Pointer y = OnPixelGrid(b);
  double range = parameters.dynamicRange;
  if (range <= 0.0)
  {
    double low = std::numeric_limits<double>::max();
    double high = std::numeric_limits<double>::lowest();
    for (const RealImageType * image : { x.GetPointer(), y.GetPointer() })
    {
      for (itk::ImageRegionConstIterator<RealImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
      {
        low = std::min(low, it.Get());
        high = std::max(high, it.Get());
      }
    }
    range = high > low ? high - low : 1.0;
  }
  const double c1 = std::pow(parameters.k1 * range, 2);
  const double c2 = std::pow(parameters.k2 * range, 2);
  const auto window = GaussianWindow(parameters.windowSize, parameters.sigma);

  // Fewer scales than requested: the weights used are renormalized to sum to one.
  double weightSum = 1.0;
  if (scales < parameters.scales)
  {
    weightSum = 0.0;
    for (unsigned int s = 0; s < scales; ++s)
    {
      weightSum += parameters.weights[s];
    }
  }
  double result = 1.0;
  for (unsigned int s = 0; s < scales; ++s)
  {
    const ScaleTerms terms = SSIMTerms(x, y, window, c1, c2);
    const double value = s + 1 < scales ? terms.contrastStructure : terms.ssim;
    result *= std::pow(std::max(0.0, value), parameters.weights[s] / weightSum);
    if (s + 1 < scales)
    {
      x = Halve(x);
      y = Halve(y);
    }
  }
  return result;
}

} // namespace uraft
