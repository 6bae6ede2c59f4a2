#ifndef uraftSimulationTestUtilities_h
#define uraftSimulationTestUtilities_h

#include "uraftImageTypes.h"

#include "itkWarpImageFilter.h"

#include <cmath>
#include <cstddef>

namespace uraft::test
{

/** Normalised cross-correlation of two images of one size, ignoring `border` pixels on each side. */
inline double
NCC(const ImageType * a, const ImageType * b, unsigned border = 0)
{
  const auto size = a->GetLargestPossibleRegion().GetSize();
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, n = 0;
  for (unsigned y = border; y + border < size[1]; ++y)
  {
    for (unsigned x = border; x + border < size[0]; ++x)
    {
      const double u = a->GetBufferPointer()[y * size[0] + x];
      const double v = b->GetBufferPointer()[y * size[0] + x];
      sa += u;
      sb += v;
      saa += u * u;
      sbb += v * v;
      sab += u * v;
      n += 1;
    }
  }
  const double va = saa - sa * sa / n;
  const double vb = sbb - sb * sb / n;
  return (sab - sa * sb / n) / std::sqrt(va * vb);
}

/** Mean absolute difference, ignoring `border` pixels on each side. */
inline double
MeanAbsoluteError(const ImageType * a, const ImageType * b, unsigned border = 0)
{
  const auto size = a->GetLargestPossibleRegion().GetSize();
  double sum = 0, n = 0;
  for (unsigned y = border; y + border < size[1]; ++y)
  {
    for (unsigned x = border; x + border < size[0]; ++x)
    {
      sum += std::abs(a->GetBufferPointer()[y * size[0] + x] - b->GetBufferPointer()[y * size[0] + x]);
      n += 1;
    }
  }
  return sum / n;
}

/** moving(x + u(x)) on the field's grid (itk::WarpImageFilter, linear interpolation). */
inline ImageType::Pointer
Warp(const ImageType * moving, const DisplacementFieldType * field)
{
  auto warp = itk::WarpImageFilter<ImageType, ImageType, DisplacementFieldType>::New();
  warp->SetInput(moving);
  warp->SetDisplacementField(field);
  warp->SetOutputParametersFromImage(field);
  warp->SetEdgePaddingValue(0.0f);
  warp->Update();
  return warp->GetOutput();
}

inline double
LargestMagnitude(const DisplacementFieldType * field)
{
  double largest = 0.0;
  const std::size_t count = field->GetBufferedRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < count; ++i)
  {
    largest = std::max(largest, static_cast<double>(field->GetBufferPointer()[i].GetNorm()));
  }
  return largest;
}

inline bool
BitIdentical(const ImageType * a, const ImageType * b)
{
  const std::size_t count = a->GetBufferedRegion().GetNumberOfPixels();
  if (count != b->GetBufferedRegion().GetNumberOfPixels())
  {
    return false;
  }
  for (std::size_t i = 0; i < count; ++i)
  {
    if (a->GetBufferPointer()[i] != b->GetBufferPointer()[i])
    {
      return false;
    }
  }
  return true;
}

} // namespace uraft::test

#endif
