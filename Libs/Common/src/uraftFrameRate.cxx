#include "uraftFrameRate.h"

#include <algorithm>
#include <cstddef>

namespace uraft
{

double
FrameRate(const std::vector<double> & timestamps)
{
  if (timestamps.size() < 2)
  {
    return 0.0;
  }
  std::vector<double> intervals;
  intervals.reserve(timestamps.size() - 1);
  for (std::size_t i = 1; i < timestamps.size(); ++i)
  {
    intervals.push_back(timestamps[i] - timestamps[i - 1]);
  }
  const auto middle = intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2);
  std::nth_element(intervals.begin(), middle, intervals.end());
  double median = *middle;
  if (intervals.size() % 2 == 0)
  {
    median = 0.5 * (median + *std::max_element(intervals.begin(), middle));
  }
  return median > 0.0 ? 1.0 / median : 0.0;
}

} // namespace uraft
