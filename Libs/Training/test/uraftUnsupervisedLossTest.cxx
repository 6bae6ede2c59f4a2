#include "uraftSpatialTransformer.h"
#include "uraftUnsupervisedLoss.h"

#include <gtest/gtest.h>

using namespace uraft;

TEST(MultiScaleSSIM, ScalesFollowTheImageSize)
{
  EXPECT_EQ(MaximumSSIMScales(161, 200), 5);
  EXPECT_EQ(MaximumSSIMScales(160, 200), 4);
  EXPECT_EQ(MaximumSSIMScales(128, 128), 4);
  EXPECT_EQ(MaximumSSIMScales(64, 64), 3);
  EXPECT_EQ(MaximumSSIMScales(10, 64), 0);
}

TEST(MultiScaleSSIM, IsOneForIdenticalImagesAndDropsWithNoise)
{
  torch::manual_seed(3);
  auto image = torch::rand({ 2, 1, 96, 96 });
  EXPECT_NEAR(MultiScaleSSIM(image, image).min().item<double>(), 1.0, 1e-5);
  auto noisy = (image + 0.2 * torch::randn_like(image)).clamp(0, 1);
  auto value = MultiScaleSSIM(image, noisy).mean().item<double>();
  EXPECT_LT(value, 0.95);
  EXPECT_GT(value, 0.0);
}

TEST(Smoothness, IsZeroForConstantFlowAndPositiveOtherwise)
{
  EXPECT_NEAR(Smoothness(torch::full({ 1, 2, 16, 16 }, 2.5)).item<double>(), 0.0, 1e-9);
  EXPECT_GT(Smoothness(torch::randn({ 1, 2, 16, 16 })).item<double>(), 0.1);
  auto image = torch::rand({ 1, 1, 16, 16 });
  auto flow = torch::randn({ 1, 2, 16, 16 });
  EXPECT_LT(Smoothness(flow, image, 10.0).item<double>(), Smoothness(flow).item<double>());
}

TEST(DirectionalLoss, IsLowerForTheTrueFlowThanForZero)
{
  torch::manual_seed(5);
  auto texture = torch::nn::functional::avg_pool2d(torch::rand({ 1, 1, 72, 72 }) * 2 - 1,
                                                   torch::nn::functional::AvgPool2dFuncOptions(3).stride(1));
  auto moving = texture.slice(2, 0, 64).slice(3, 0, 64);
  // fixed(x) = moving(x + 2): the true flow is +2 px in x.
  auto trueFlow = torch::zeros({ 1, 2, 64, 64 });
  trueFlow.select(1, 0).fill_(2.0);
  auto fixed = WarpImage(moving, trueFlow);
  UnsupervisedLossOptions options;
  auto atTruth = DirectionalLoss({ trueFlow }, fixed, moving, options).total.item<double>();
  auto atZero = DirectionalLoss({ torch::zeros_like(trueFlow) }, fixed, moving, options).total.item<double>();
  EXPECT_LT(atTruth, 0.5 * atZero);
}

TEST(IterationWeightedMean, WeighsTheLastIterationMost)
{
  // gamma 0.5 over terms 1, 2, 3: (0.25 x 1 + 0.5 x 2 + 1 x 3) / 1.75.
  const auto mean = IterationWeightedMean(3, 0.5, [](int i) { return torch::full({}, i + 1.0); });
  EXPECT_NEAR(mean.item<double>(), 4.25 / 1.75, 1e-6);
  EXPECT_NEAR(IterationWeightedMean(1, 0.8, [](int) { return torch::full({}, 7.0); }).item<double>(), 7.0, 1e-6);
}
