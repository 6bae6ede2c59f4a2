#include "uraftImageTypes.h"

#include "uraftFrameRate.h"

namespace uraft
{

double
ImageSequence::FrameRate() const
{
  return uraft::FrameRate(timestamps);
}

} // namespace uraft
