#include "uraftRegistrationMetrics.h"

#include "uraftMetricRegionInternal.h"

#include "itkDisplacementFieldJacobianDeterminantFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uraft
{
namespace
{

/** Statistics of f(index) >= 0 over the evaluated region. */
template <typename TImage, typename F>
MagnitudeStatistics Statistics(const TImage * grid, const MetricRegion & region, F f)
{
  MagnitudeStatistics s;
  double sum = 0.0;
  double sumOfSquares = 0.0;
  const auto evaluated = detail::EvaluatedRegion(grid, region);
  for (itk::ImageRegionConstIteratorWithIndex<TImage> it(grid, evaluated); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    if (!detail::Inside(region, index))
    {
      continue;
    }
    const double value = f(index);
    sum += value;
    sumOfSquares += value * value;
    s.maximum = std::max(s.maximum, value);
    ++s.pixels;
  }
  if (s.pixels == 0)
  {
    throw std::invalid_argument("the metric's region holds no pixel");
  }
  s.mean = sum / static_cast<double>(s.pixels);
  s.rms = std::sqrt(sumOfSquares / static_cast<double>(s.pixels));
  return s;
}

} // namespace

MagnitudeStatistics EndPointError(const DisplacementFieldType * estimated, const DisplacementFieldType * truth,
                                  const MetricRegion & region)
{
  detail::RequireSameGrid(estimated, truth, "EndPointError");
  return Statistics<DisplacementFieldType>(truth, region, [&](const DisplacementFieldType::IndexType & index) {
    return static_cast<double>((estimated->GetPixel(index) - truth->GetPixel(index)).GetNorm());
  });
}

double MeanEndPointError(const DisplacementFieldType * estimated, const DisplacementFieldType * truth,
                         const MetricRegion & region)
{
  return EndPointError(estimated, truth, region).mean;
}

double ResidualMotion(const DisplacementFieldType * truth, const DisplacementFieldType * estimated,
                      const MetricRegion & region)
{
  detail::RequireSameGrid(estimated, truth, "ResidualMotion");
  return Statistics<DisplacementFieldType>(truth, region, [&](const DisplacementFieldType::IndexType & index) {
           return static_cast<double>((truth->GetPixel(index) - estimated->GetPixel(index)).GetNorm());
         })
    .mean;
}

MagnitudeStatistics DisplacementMagnitude(const DisplacementFieldType * field, const MetricRegion & region)
{
  if (!field)
  {
    throw std::invalid_argument("DisplacementMagnitude: missing field");
  }
  return Statistics<DisplacementFieldType>(field, region, [&](const DisplacementFieldType::IndexType & index) {
    return static_cast<double>(field->GetPixel(index).GetNorm());
  });
}

double MeanDisplacementMagnitude(const DisplacementFieldType * field, const MetricRegion & region)
{
  return DisplacementMagnitude(field, region).mean;
}

ImageType::Pointer JacobianDeterminant(const DisplacementFieldType * field)
{
  if (!field)
  {
    throw std::invalid_argument("JacobianDeterminant: missing field");
  }
  // The ITK filter differentiates along the grid axes, scaled by the spacing, but ignores the direction. With
  // y = D x' (x' grid-aligned mm), det(I + du/dy) = det(I + du/dx' D^-1) = det(I + d(D^-1 u)/dx'), so the
  // vectors are expressed in grid-aligned coordinates first.
  DisplacementFieldType::ConstPointer input = field;
  const auto & direction = field->GetDirection();
  bool identity = true;
  for (unsigned int i = 0; i < ImageDimension; ++i)
  {
    for (unsigned int j = 0; j < ImageDimension; ++j)
    {
      identity = identity && std::abs(direction[i][j] - (i == j ? 1.0 : 0.0)) < 1e-12;
    }
  }
  if (!identity)
  {
    const auto inverse = field->GetInverseDirection();
    auto aligned = DisplacementFieldType::New();
    aligned->CopyInformation(field);
    aligned->SetRegions(field->GetBufferedRegion());
    aligned->Allocate();
    itk::ImageRegionConstIterator<DisplacementFieldType> in(field, field->GetBufferedRegion());
    itk::ImageRegionIterator<DisplacementFieldType> out(aligned, aligned->GetBufferedRegion());
    for (; !in.IsAtEnd(); ++in, ++out)
    {
      const VectorType & u = in.Get();
      VectorType v;
      for (unsigned int i = 0; i < ImageDimension; ++i)
      {
        v[i] = static_cast<float>(inverse[i][0] * u[0] + inverse[i][1] * u[1]);
      }
      out.Set(v);
    }
    input = aligned;
  }
  using FilterType = itk::DisplacementFieldJacobianDeterminantFilter<DisplacementFieldType, float, ImageType>;
  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->SetUseImageSpacing(true);
  filter->Update();
  ImageType::Pointer determinant = filter->GetOutput();
  determinant->DisconnectPipeline();
  return determinant;
}

double FoldingPercentage(const DisplacementFieldType * field, const MetricRegion & region)
{
  const auto determinant = JacobianDeterminant(field);
  const auto s = Statistics<ImageType>(determinant, region, [&](const ImageType::IndexType & index) {
    return determinant->GetPixel(index) <= 0.0f ? 1.0 : 0.0;
  });
  return 100.0 * s.mean;
}

double MeanValue(const ImageType * image, const MetricRegion & region)
{
  if (!image)
  {
    throw std::invalid_argument("MeanValue: missing image");
  }
  return Statistics<ImageType>(image, region, [&](const ImageType::IndexType & index) {
           return static_cast<double>(image->GetPixel(index));
         })
    .mean;
}

} // namespace uraft
