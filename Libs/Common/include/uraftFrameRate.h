#ifndef uraftFrameRate_h
#define uraftFrameRate_h

#include <vector>

namespace uraft
{

/** Frames per second from the median interval between time stamps (s); 0 for fewer than two stamps or a median
 *  interval that is not positive. */
double FrameRate(const std::vector<double> & timestamps);

} // namespace uraft

#endif
