#include "uraftFeatureMatchingLoss.h"
#include "uraftFeatureMapTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace uraft;
using uraft::test::UniformFlow;

namespace
{

/** Distinct random features: each cell's correlation with itself far exceeds that with any other cell. */
torch::Tensor
DistinctFeatures(int64_t height, int64_t width)
{
  torch::manual_seed(11);
  return 6.0 * torch::randn({ 2, 64, height, width });
}

} // namespace

TEST(FeatureMatchingLoss, IsLowAtTheTrueMatchAndHighElsewhere)
{
  const auto features = DistinctFeatures(6, 7);
  const double atMatch = FeatureMatchingLoss(features, features, UniformFlow(features, 0, 0)).item<double>();
  const double offByOneCell = FeatureMatchingLoss(features, features, UniformFlow(features, 8, 0)).item<double>();
  EXPECT_LT(atMatch, 0.05);
  EXPECT_GT(offByOneCell, 10.0);

  // The moving features one cell to the right of the fixed ones: the match is at +8 px in x.
  const auto shifted = torch::roll(features, { 1 }, { 3 });
  EXPECT_LT(FeatureMatchingLoss(features, shifted, UniformFlow(features, 8, 0)).item<double>(), 0.05);
}

TEST(FeatureMatchingLoss, SpreadsASubCellMatchOverItsNeighbours)
{
  const auto features = DistinctFeatures(6, 7);
  // Half a cell: the target is split equally between two cells, so the best possible loss is log 2 and
  // confident features (all mass on one cell) pay about half their log-odds.
  const double halfCell = FeatureMatchingLoss(features, features, UniformFlow(features, 4, 0)).item<double>();
  EXPECT_GT(halfCell, std::log(2.0));
  const auto uniform = torch::zeros_like(features);
  EXPECT_NEAR(FeatureMatchingLoss(uniform, uniform, UniformFlow(features, 4, 0)).item<double>(), std::log(42.0), 1e-4);
}

TEST(FeatureMatchingLoss, IgnoresCellsWhoseMatchLeavesTheImage)
{
  const auto features = DistinctFeatures(4, 4);
  // Every match lies outside: nothing counts, and the loss is zero rather than undefined.
  EXPECT_EQ(FeatureMatchingLoss(features, features, UniformFlow(features, 64, 0)).item<double>(), 0.0);
  // Only the last column's matches lie outside; the others are exact.
  const auto shifted = torch::roll(features, { -1 }, { 3 });
  EXPECT_LT(FeatureMatchingLoss(features, shifted, UniformFlow(features, -8, 0)).item<double>(), 0.05);
}

TEST(FeatureMatchingLoss, RejectsMismatchedShapes)
{
  const auto features = DistinctFeatures(4, 4);
  EXPECT_THROW(FeatureMatchingLoss(features, features.narrow(3, 0, 3), UniformFlow(features, 0, 0)), c10::Error);
  EXPECT_THROW(FeatureMatchingLoss(features, features, torch::zeros({ 2, 2, 16, 16 })), c10::Error);
}
