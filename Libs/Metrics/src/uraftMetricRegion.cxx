#include "uraftMetricRegionInternal.h"

#include "uraftImageIO.h"

#include <stdexcept>
#include <string>

namespace uraft::detail
{

ImageType::RegionType EvaluatedRegion(const itk::ImageBase<ImageDimension> * grid, const MetricRegion & region)
{
  ImageType::RegionType evaluated = grid->GetLargestPossibleRegion();
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    if (evaluated.GetSize(d) <= 2 * static_cast<itk::SizeValueType>(region.borderMargin))
    {
      throw std::invalid_argument("a border margin of " + std::to_string(region.borderMargin) +
                                  " pixels leaves no pixel of the image to evaluate");
    }
  }
  evaluated.ShrinkByRadius(region.borderMargin);
  if (region.mask && !SameGrid(region.mask, grid))
  {
    throw std::invalid_argument("the metric's mask is not on the image grid");
  }
  return evaluated;
}

bool Inside(const MetricRegion & region, const ImageType::IndexType & index)
{
  return !region.mask || region.mask->GetPixel(index) != 0;
}

void RequireSameGrid(const itk::ImageBase<ImageDimension> * a, const itk::ImageBase<ImageDimension> * b,
                     const char * what)
{
  if (!a || !b)
  {
    throw std::invalid_argument(std::string(what) + ": missing input");
  }
  if (!SameGrid(a, b))
  {
    throw std::invalid_argument(std::string(what) + ": the inputs are not on the same grid");
  }
}

} // namespace uraft::detail
