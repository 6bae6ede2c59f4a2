#include "uraftFineUpdateBlock.h"

#include <gtest/gtest.h>

using namespace uraft;

TEST(FineUpdateBlock, ItCorrectsTheFlowOfAnyImageSizeAndAZeroCorrectionLeavesItAsItIs)
{
  torch::manual_seed(3);
  FineUpdateBlock block;
  {
    torch::NoGradGuard noGrad;
    block->named_parameters()["layers.10.weight"].zero_();
    block->named_parameters()["layers.10.bias"].zero_();
  }
  const auto fixed = torch::randn({ 2, 1, 37, 50 });
  const auto moving = torch::randn({ 2, 1, 37, 50 });
  const auto flow = torch::randn({ 2, 2, 37, 50 });
  const auto flows = block->forward(fixed, moving, flow, 3);
  ASSERT_EQ(flows.size(), 3U);
  for (const auto & each : flows)
  {
    EXPECT_EQ(each.sizes(), flow.sizes()); // any size, not only multiples of the block
    EXPECT_TRUE(torch::equal(each, flow));
  }
}

TEST(FineUpdateBlock, EveryIterationCorrectsTheFlowItIsGiven)
{
  torch::manual_seed(4);
  FineUpdateBlock block;
  {
    torch::NoGradGuard noGrad;
    for (auto & parameter : block->parameters())
    {
      parameter.normal_(0.0, 0.05);
    }
  }
  const auto fixed = torch::randn({ 1, 1, 32, 32 });
  const auto moving = torch::randn({ 1, 1, 32, 32 });
  const auto zero = torch::zeros({ 1, 2, 32, 32 });
  const auto flows = block->forward(fixed, moving, zero, 2);
  EXPECT_GT((flows[0] - zero).abs().max().item<double>(), 0.0);
  EXPECT_GT((flows[1] - flows[0]).abs().max().item<double>(), 0.0);
  // The second iteration is the first one applied to the first one's flow.
  const auto again = block->forward(fixed, moving, flows[0], 1);
  EXPECT_TRUE(torch::allclose(again[0], flows[1], 1e-5, 1e-5));
  // Gradients reach every layer.
  flows[1].sum().backward();
  for (const auto & parameter : block->parameters())
  {
    EXPECT_GT(parameter.grad().abs().sum().item<double>(), 0.0);
  }
}

TEST(FineUpdateBlock, EchoesBrighterThanTheNormalisedRangeCorrectAsOnesAtItsTop)
{
  torch::manual_seed(5);
  FineUpdateBlock block;
  auto fixed = torch::rand({ 1, 1, 32, 32 }) * 2.0 - 1.0;
  auto moving = torch::rand({ 1, 1, 32, 32 }) * 2.0 - 1.0;
  const auto flow = torch::zeros({ 1, 2, 32, 32 });
  fixed.index_put_({ 0, 0, 10, 12 }, 1.0);
  moving.index_put_({ 0, 0, 11, 12 }, -1.0);
  const auto atTop = block->forward(fixed, moving, flow, 1)[0];
  fixed.index_put_({ 0, 0, 10, 12 }, 80.0); // a wire in water, as normalised on a phantom recording
  moving.index_put_({ 0, 0, 11, 12 }, -5.0);
  EXPECT_TRUE(torch::equal(block->forward(fixed, moving, flow, 1)[0], atTop));
}

TEST(FineUpdateBlock, LocalContrastIgnoresGainAndOffsetAndKeepsFlatAreasNearZero)
{
  torch::manual_seed(6);
  const auto speckle = torch::randn({ 1, 1, 40, 40 });
  const auto contrast = FineUpdateBlockImpl::LocalContrast(speckle);
  EXPECT_NEAR(contrast.std().item<double>(), 1.0, 0.1);
  const auto brighter = FineUpdateBlockImpl::LocalContrast(3.0 * speckle + 0.4);
  EXPECT_LT((brighter - contrast).abs().max().item<double>(), 0.01 * contrast.abs().max().item<double>());
  EXPECT_LT(FineUpdateBlockImpl::LocalContrast(torch::full({ 1, 1, 40, 40 }, -1.0)).abs().max().item<double>(), 1e-5);
  const auto faintNoise = FineUpdateBlockImpl::LocalContrast(0.01 * speckle - 1.0);
  EXPECT_LT(faintNoise.std().item<double>(), 0.15); // water's noise is not made into speckle
}

TEST(FineUpdateBlock, LocalContrastUsesTheClippedWindowsMeans)
{
  // LibTorch's average pooling over the clipped windows, rows then columns, as the block was trained with.
  namespace F = torch::nn::functional;
  constexpr int64_t window = FineUpdateBlockImpl::ContrastWindow;
  const auto rows =
    F::AvgPool2dFuncOptions({ window, 1 }).stride(1).padding({ window / 2, 0 }).count_include_pad(false);
  const auto columns =
    F::AvgPool2dFuncOptions({ 1, window }).stride(1).padding({ 0, window / 2 }).count_include_pad(false);
  const auto pooled = [&](const torch::Tensor & x) { return F::avg_pool2d(F::avg_pool2d(x, rows), columns); };
  torch::manual_seed(7);
  const auto images = torch::rand({ 1, 1, 616, 820 }) * 2.0 - 1.0; // a recording's size, the clamped range
  const auto mean = pooled(images);
  const auto variance = (pooled(images * images) - mean * mean).clamp_min(0.0);
  const auto expected =
    (images - mean) / (variance + FineUpdateBlockImpl::ContrastFloor * FineUpdateBlockImpl::ContrastFloor).sqrt();
  EXPECT_LT((FineUpdateBlockImpl::LocalContrast(images) - expected).abs().max().item<double>(), 1e-4);
}

TEST(FineUpdateBlock, PreparedImagesGiveTheSameUpdate)
{
  torch::manual_seed(8);
  FineUpdateBlock block;
  const auto fixed = torch::randn({ 1, 1, 40, 44 });
  const auto moving = torch::randn({ 1, 1, 40, 44 });
  const auto flow = torch::randn({ 1, 2, 40, 44 });
  torch::NoGradGuard noGrad;
  EXPECT_TRUE(torch::equal(block->forward(fixed, moving, flow, 2)[1],
                           block->Update(FineUpdateBlockImpl::PrepareImages(fixed),
                                         FineUpdateBlockImpl::PrepareImages(moving), flow, 2)[1]));
}

TEST(FineUpdateBlock, MismatchedShapesAreRefused)
{
  FineUpdateBlock block;
  EXPECT_THROW(block->forward(torch::zeros({ 1, 1, 32, 32 }), torch::zeros({ 1, 1, 32, 31 }), torch::zeros({ 1, 2, 32, 32 }), 1),
               c10::Error);
  EXPECT_THROW(block->forward(torch::zeros({ 1, 1, 32, 32 }), torch::zeros({ 1, 1, 32, 32 }), torch::zeros({ 1, 1, 32, 32 }), 1),
               c10::Error);
}

TEST(FineUpdateBlock, MatchingCostsAreZeroAtTheOffsetThatAlignsTheImages)
{
  torch::manual_seed(5);
  constexpr int64_t r = FineUpdateBlockImpl::SearchRadius;
  const auto fixed = torch::randn({ 1, 1, 32, 32 });
  // warped(x) = fixed(x - (1, 2)): shifted back by the offset (1, 2) (rows, columns), it is the fixed image.
  const auto warped = torch::roll(fixed, { 1, 2 }, { 2, 3 });
  const auto costs = FineUpdateBlockImpl::MatchingCosts(fixed, warped);
  ASSERT_EQ(costs.sizes(), (std::vector<int64_t>{ 1, (2 * r + 1) * (2 * r + 1), 8, 8 }));
  const auto interior = costs.slice(2, 1, 7).slice(3, 1, 7);
  const int64_t aligned = (1 + r) * (2 * r + 1) + (2 + r);
  EXPECT_LT(interior.select(1, aligned).abs().max().item<double>(), 1e-6);
  // Every other offset leaves a difference in every interior block.
  EXPECT_TRUE(torch::equal(interior.argmin(1), torch::full({ 1, 6, 6 }, aligned, torch::kLong)));
  EXPECT_GT(interior.select(1, r * (2 * r + 1) + r).min().item<double>(), 0.1);
}
