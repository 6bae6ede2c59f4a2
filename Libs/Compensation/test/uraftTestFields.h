#ifndef uraftTestFields_h
#define uraftTestFields_h

#include "uraftImageTypes.h"

namespace uraft::test
{

/** A zero displacement field of nx x ny pixels of 0.3 x 0.25 mm, for the analysis tests. */
inline DisplacementFieldType::Pointer MakeField(unsigned nx, unsigned ny)
{
  auto field = DisplacementFieldType::New();
  DisplacementFieldType::RegionType region;
  region.SetSize({ { nx, ny } });
  field->SetRegions(region);
  const double spacing[2] = { 0.3, 0.25 };
  field->SetSpacing(spacing);
  field->Allocate();
  field->FillBuffer(VectorType(0.0f));
  return field;
}

} // namespace uraft::test

#endif
