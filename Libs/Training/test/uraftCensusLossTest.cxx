#include "uraftCensusLoss.h"
#include "uraftShiftedTexture.h"
#include "uraftSpatialTransformer.h"
#include "uraftUnsupervisedLoss.h"

#include <gtest/gtest.h>

using namespace uraft;

TEST(CensusLoss, IsZeroForIdenticalImagesAndUnchangedByGainAndOffset)
{
  std::mt19937_64 random(2);
  const auto pair = ShiftedTexture(random);
  EXPECT_LT(CensusLoss(pair.fixed, pair.fixed).item<double>(), 1e-6);
  const double loss = CensusLoss(pair.fixed, pair.moving).item<double>();
  EXPECT_GT(loss, 0.05);
  // A 30 % gain and an offset on one image, another gain on the other: the same loss.
  EXPECT_NEAR(CensusLoss(1.3 * pair.fixed + 20.0, 0.8 * pair.moving - 5.0).item<double>(), loss, 1e-4 * loss);
  EXPECT_LT(CensusLoss(pair.fixed, 1.3 * pair.fixed + 20.0).item<double>(), 1e-6);
}

TEST(CensusLoss, IsLowestAtTheTrueFlowAndLeadsTowardsIt)
{
  std::mt19937_64 random(2);
  const auto pair = ShiftedTexture(random);
  auto lossAt = [&](const torch::Tensor & flow) {
    return CensusLoss(pair.fixed, WarpImage(pair.moving, flow), InsideFrameMask(flow));
  };
  const double atTruth = lossAt(pair.trueFlow).item<double>();
  EXPECT_LT(atTruth, 0.2 * lossAt(torch::zeros_like(pair.trueFlow)).item<double>());
  EXPECT_LT(atTruth, 0.5 * lossAt(pair.trueFlow + 0.5).item<double>());
  // Its gradient at half the true flow points to the truth.
  auto half = (0.5 * pair.trueFlow).requires_grad_(true);
  lossAt(half).backward();
  const auto step = -half.grad().mean({ 0, 2, 3 });
  EXPECT_GT(step[0].item<double>(), 0.0);
  EXPECT_LT(step[1].item<double>(), 0.0);
}

TEST(CensusLoss, IsFiniteWithAFiniteGradientOnFlatImages)
{
  // Crops of black borders or water are constant: their census must not be 0 / 0.
  auto flat = torch::full({ 2, 1, 32, 32 }, 0.5, torch::requires_grad());
  auto other = torch::full({ 2, 1, 32, 32 }, 0.5);
  other.select(0, 1).add_(torch::rand({ 1, 32, 32 }));
  CensusLoss(flat, other).backward();
  EXPECT_TRUE(torch::isfinite(flat.grad()).all().item<bool>());
  EXPECT_LT(CensusLoss(flat.detach(), flat.detach()).item<double>(), 1e-6);
}

TEST(DirectionalLoss, WithTheCensusTermIsStillLowerForTheTrueFlow)
{
  std::mt19937_64 random(2);
  const auto pair = ShiftedTexture(random);
  UnsupervisedLossOptions options;
  options.censusWeight = 1.0;
  const auto fixed = pair.fixed / 127.5 - 1.0;
  const auto moving = pair.moving / 127.5 - 1.0;
  const auto atTruth = DirectionalLoss({ pair.trueFlow }, fixed, moving, options).total.item<double>();
  const auto atZero = DirectionalLoss({ torch::zeros_like(pair.trueFlow) }, fixed, moving, options).total.item<double>();
  options.censusWeight = 0.0;
  const auto withoutCensus =
    DirectionalLoss({ torch::zeros_like(pair.trueFlow) }, fixed, moving, options).total.item<double>();
  EXPECT_LT(atTruth, 1e-3);
  EXPECT_GT(atZero, withoutCensus + 0.05) << "the census term adds the mismatch of a wrong flow";
}
