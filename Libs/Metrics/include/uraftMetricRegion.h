#ifndef uraftMetricRegion_h
#define uraftMetricRegion_h

#include "uraftImageTypes.h"

namespace uraft
{

/** Binary mask on an image's grid: non-zero pixels are inside. */
using MaskImageType = itk::Image<unsigned char, ImageDimension>;

/** The pixels a metric is evaluated on: all pixels of the grid, less `borderMargin` pixels along each edge
 *  (where registration results are least reliable), and, when `mask` is set, only where the mask is non-zero.
 *  The mask must lie on the same grid as the images or fields it is used with. */
struct MetricRegion
{
  const MaskImageType * mask = nullptr;
  unsigned int borderMargin = 0;
};

} // namespace uraft

#endif
