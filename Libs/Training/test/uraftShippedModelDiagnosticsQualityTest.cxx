// Acceptance targets for what the shipped model does with its correlation (Docs/Training.md). Run with
// `ctest --preset model-quality`; the numbers are printed for the documentation.

#include "uraftFlowEstimator.h"
#include "uraftModelDiagnostics.h"
#include "uraftTrainingData.h"

#include <gtest/gtest.h>

#include <iostream>

using namespace uraft;

TEST(ShippedModelQuality, RefinementFollowsTheCorrelation)
{
  Model model;
  try
  {
    model = LoadModel(DefaultModelPath());
  }
  catch (const std::exception & error)
  {
    GTEST_SKIP() << "no shipped model: " << error.what();
  }
  SetNumberOfThreads(2);
  // The validation pairs of URAFTTrain's default --validationPairs, at the shipped model's crop size.
  SimulatedPairOptions options;
  options.size = 96;
  const ModelDiagnostics d = DiagnoseModel(model, MakeSimulatedValidationSet(options, 8));

  for (const auto & [iterations, error] : d.endPointErrorByIterations)
  {
    std::cout << "EPE after " << iterations << " iterations: " << error << " px\n";
  }
  std::cout << "EPE started at the true flow: " << d.endPointErrorFromTruth << " px\n"
            << "correlation peak from the true match: " << d.correlationPeakDistance << " cells (zero motion "
            << d.zeroMotionDistance << ")\n"
            << "feature cells matching themselves: " << 100.0 * d.selfMatchFraction << " %\n";

  const double first = d.endPointErrorByIterations.front().second;
  const double last = d.endPointErrorByIterations.back().second;
  EXPECT_LT(last, 0.8 * first) << "refinement iterations should improve the first estimate";
  EXPECT_LT(d.endPointErrorFromTruth, 0.5) << "a start at the true flow should be kept";
  EXPECT_LT(d.correlationPeakDistance, d.zeroMotionDistance) << "the correlation should peak nearer the true match";
  EXPECT_GT(d.selfMatchFraction, 0.9) << "features should tell a cell from its neighbours";
}
