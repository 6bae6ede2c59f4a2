#ifndef uraftConfidenceCalibration_h
#define uraftConfidenceCalibration_h

#include "uraftMetricRegion.h"

#include <cstddef>
#include <utility>
#include <vector>

namespace uraft
{

/** How well a per-pixel confidence ranks a field's true errors, over the pixels of many pairs: the Spearman rank
 *  correlation of (1 - confidence) with the end-point error, and the mean error of the more confident half of the
 *  pixels over that of the rest (below 0.5: the confident half is at least twice as accurate). */
class ConfidenceCalibration
{
public:
  /** Adds every `stride`-th pixel of the region: its confidence and ||estimated - truth||, in pixels of the grid. */
  void Add(const ImageType * confidence, const DisplacementFieldType * estimated, const DisplacementFieldType * truth,
           const MetricRegion & region = {}, std::size_t stride = 1);
  /** Spearman's rho of (1 - confidence) and the error, ties ranked by their mean rank; 0 with fewer than 2 pixels. */
  double RankCorrelation() const;
  /** Mean error of the more confident half over that of the less confident half; NaN with fewer than 2 pixels. */
  double ConfidentErrorRatio() const;
  std::size_t Pixels() const { return m_Samples.size(); }

private:
  std::vector<std::pair<double, double>> m_Samples; ///< confidence, error
};

} // namespace uraft

#endif
