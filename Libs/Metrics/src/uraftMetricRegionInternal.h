#ifndef uraftMetricRegionInternal_h
#define uraftMetricRegionInternal_h

#include "uraftMetricRegion.h"

namespace uraft::detail
{

/** The grid's region less the border margin; checks that the mask, if any, lies on the grid. */
ImageType::RegionType EvaluatedRegion(const itk::ImageBase<ImageDimension> * grid, const MetricRegion & region);

/** True where the region's mask (if any) is non-zero. */
bool Inside(const MetricRegion & region, const ImageType::IndexType & index);

/** Throws std::invalid_argument unless both exist and share a grid. */
void RequireSameGrid(const itk::ImageBase<ImageDimension> * a, const itk::ImageBase<ImageDimension> * b,
                     const char * what);

} // namespace uraft::detail

#endif
