// Acceptance targets for what the shipped model does with its correlation (Docs/Training.md), and a regression guard
// of today's values. Run with `ctest --preset model-quality`; the numbers are printed for the documentation.

#include "uraftFlowEstimator.h"
#include "uraftModelDiagnostics.h"
#include "uraftTrainingData.h"

#include <gtest/gtest.h>

#include <iostream>
#include <optional>

using namespace uraft;

namespace
{

/** The shipped model's diagnostics on the validation pairs of URAFTTrain's default --validationPairs, at the
 *  shipped model's crop size, computed once; nullopt without a shipped model. */
const std::optional<ModelDiagnostics> &
ShippedDiagnostics()
{
  static const std::optional<ModelDiagnostics> diagnostics = []() -> std::optional<ModelDiagnostics> {
    Model model;
    try
    {
      model = LoadModel(DefaultModelPath());
    }
    catch (const std::exception &)
    {
      return std::nullopt;
    }
    SetNumberOfThreads(2);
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
    return d;
  }();
  return diagnostics;
}

} // namespace

#define REQUIRE_SHIPPED_DIAGNOSTICS()                                                                              \
  if (!ShippedDiagnostics())                                                                                        \
  {                                                                                                                 \
    GTEST_SKIP() << "no shipped model under share/URAFT/Models";                                                   \
  }

TEST(ShippedModelQuality, RefinementFollowsTheCorrelation)
{
  REQUIRE_SHIPPED_DIAGNOSTICS();
  const ModelDiagnostics & d = *ShippedDiagnostics();
  const double first = d.endPointErrorByIterations.front().second;
  const double last = d.endPointErrorByIterations.back().second;
  EXPECT_LT(last, 0.8 * first) << "refinement iterations should improve the first estimate";
  EXPECT_LT(d.endPointErrorFromTruth, 0.5) << "a start at the true flow should be kept";
  EXPECT_LT(d.correlationPeakDistance, d.zeroMotionDistance) << "the correlation should peak nearer the true match";
  EXPECT_GT(d.selfMatchFraction, 0.9) << "features should tell a cell from its neighbours";
}

TEST(ShippedModelRegression, DiagnosticsStayAtTodaysValues)
{
  // A guard in the default preset while RefinementFollowsTheCorrelation fails: today's 2.12 px at 12 iterations,
  // a drift of 0.97 px from a start at the true flow and 83 % of feature cells matching themselves
  // (Docs/Results.md).
  REQUIRE_SHIPPED_DIAGNOSTICS();
  const ModelDiagnostics & d = *ShippedDiagnostics();
  ASSERT_EQ(d.endPointErrorByIterations.back().first, 12);
  EXPECT_LT(d.endPointErrorByIterations.back().second, 2.2);
  EXPECT_LT(d.endPointErrorFromTruth, 1.02);
  EXPECT_GT(d.selfMatchFraction, 0.81);
}
