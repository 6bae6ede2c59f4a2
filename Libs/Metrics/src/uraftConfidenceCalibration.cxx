#include "uraftConfidenceCalibration.h"

#include "itkImageRegionConstIteratorWithIndex.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace uraft
{
namespace
{

/** Ranks 1..n of the values, ties at their mean rank. */
std::vector<double> Ranks(const std::vector<double> & values)
{
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();)
  {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]])
    {
      ++j;
    }
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k)
    {
      ranks[order[k]] = rank;
    }
    i = j + 1;
  }
  return ranks;
}

} // namespace

void
ConfidenceCalibration::Add(const ImageType * confidence, const DisplacementFieldType * estimated,
                           const DisplacementFieldType * truth, const MetricRegion & region, std::size_t stride)
{
  const auto grid = truth->GetLargestPossibleRegion();
  if (confidence->GetLargestPossibleRegion() != grid || estimated->GetLargestPossibleRegion() != grid)
  {
    throw std::invalid_argument("the confidence, the estimate and the truth must lie on one grid");
  }
  const auto size = grid.GetSize();
  const auto spacing = truth->GetSpacing();
  const double pixel = std::sqrt(spacing[0] * spacing[1]);
  std::size_t counter = 0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(confidence, grid); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    const auto margin = static_cast<itk::IndexValueType>(region.borderMargin);
    const bool inside = index[0] >= grid.GetIndex(0) + margin &&
                        index[0] < grid.GetIndex(0) + static_cast<itk::IndexValueType>(size[0]) - margin &&
                        index[1] >= grid.GetIndex(1) + margin &&
                        index[1] < grid.GetIndex(1) + static_cast<itk::IndexValueType>(size[1]) - margin &&
                        (!region.mask || region.mask->GetPixel(index) != 0);
    if (inside && counter++ % std::max<std::size_t>(1, stride) == 0)
    {
      const double error = (estimated->GetPixel(index) - truth->GetPixel(index)).GetNorm() / pixel;
      m_Samples.emplace_back(it.Get(), error);
    }
  }
}

double
ConfidenceCalibration::RankCorrelation() const
{
  if (m_Samples.size() < 2)
  {
    return 0.0;
  }
  std::vector<double> doubt, error;
  for (const auto & [confidence, e] : m_Samples)
  {
    doubt.push_back(1.0 - confidence);
    error.push_back(e);
  }
  const std::vector<double> a = Ranks(doubt), b = Ranks(error);
  const double mean = 0.5 * (static_cast<double>(a.size()) + 1.0);
  double covariance = 0.0, varianceA = 0.0, varianceB = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    covariance += (a[i] - mean) * (b[i] - mean);
    varianceA += (a[i] - mean) * (a[i] - mean);
    varianceB += (b[i] - mean) * (b[i] - mean);
  }
  return varianceA > 0.0 && varianceB > 0.0 ? covariance / std::sqrt(varianceA * varianceB) : 0.0;
}

double
ConfidenceCalibration::ConfidentErrorRatio() const
{
  if (m_Samples.size() < 2)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<std::pair<double, double>> sorted = m_Samples;
  std::sort(sorted.begin(), sorted.end(), [](const auto & x, const auto & y) { return x.first > y.first; });
  const std::size_t half = sorted.size() / 2;
  double confident = 0.0, rest = 0.0;
  for (std::size_t i = 0; i < sorted.size(); ++i)
  {
    (i < half ? confident : rest) += sorted[i].second;
  }
  confident /= static_cast<double>(half);
  rest /= static_cast<double>(sorted.size() - half);
  return rest > 0.0 ? confident / rest : std::numeric_limits<double>::quiet_NaN();
}

} // namespace uraft
