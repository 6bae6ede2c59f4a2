#ifndef uraftFrameWarp_h
#define uraftFrameWarp_h

#include "uraftImageTypes.h"

namespace uraft
{

/** The frame warped onto the field's grid: out(x) = frame(x + u(x)) (itk::WarpImageFilter, linear interpolation,
 *  0 outside), the ITK convention of every field in the project. `workUnits` > 0 caps ITK's work units (for
 *  frames warped in parallel); 0 keeps ITK's default. */
ImageType::Pointer WarpFrame(const ImageType * frame, const DisplacementFieldType * field, unsigned workUnits = 0);

} // namespace uraft

#endif
