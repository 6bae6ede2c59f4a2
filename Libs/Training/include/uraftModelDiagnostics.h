#ifndef uraftModelDiagnostics_h
#define uraftModelDiagnostics_h

#include "uraftModelFile.h"
#include "uraftTrainingSample.h"

#include <utility>
#include <vector>

namespace uraft
{

/** What a trained model does with its correlation, measured on pairs with known flow. A model that has learned
 *  RAFT's refinement improves with iterations, stays at the true flow when started there, and has features whose
 *  correlation peaks at the true match. */
struct ModelDiagnostics
{
  std::vector<std::pair<int, double>> endPointErrorByIterations; ///< (iterations, mean EPE in pixels)
  double endPointErrorFromTruth = 0.0; ///< pixels, refinement started at the true flow (model's iterations)
  double correlationPeakDistance = 0.0; ///< feature cells from the true match to the correlation peak within the
                                        ///< lookup radius of the unmoved position
  double zeroMotionDistance = 0.0;     ///< feature cells from the true match to the unmoved position
  double selfMatchFraction = 0.0;      ///< share of fixed-image feature cells whose best match in the same image is
                                       ///< themselves
};

/** The correlation measures of ModelDiagnostics for one pair of feature maps ((1, D, h, w) each, the fixed and the
 *  moving image's) and the pair's true flow in pixels ((1, 2, 8h, 8w)), each a mean over the h x w cells; the
 *  correlation peak is searched within `radius` cells of the unmoved position, as the network's lookup does. */
struct CorrelationMeasures
{
  double peakDistance = 0.0;       ///< cells from the true match to the correlation peak
  double zeroMotionDistance = 0.0; ///< cells from the true match to the unmoved position
  double selfMatchFraction = 0.0;  ///< share of fixed cells whose best match among the fixed cells is themselves
};
CorrelationMeasures MeasureCorrelation(const torch::Tensor & fixedFeatures, const torch::Tensor & movingFeatures,
                                       const torch::Tensor & trueFlow, int radius);

/** Runs the measures of ModelDiagnostics on labelled samples (fixed, moving, trueFlow; see TrainingSample). */
ModelDiagnostics DiagnoseModel(Model & model,
                               const std::vector<TrainingSample> & samples,
                               const std::vector<int> & iterations = { 1, 2, 4, 12 });

} // namespace uraft

#endif
