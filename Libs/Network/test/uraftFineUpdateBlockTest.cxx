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

TEST(FineUpdateBlock, MismatchedShapesAreRefused)
{
  FineUpdateBlock block;
  EXPECT_THROW(block->forward(torch::zeros({ 1, 1, 32, 32 }), torch::zeros({ 1, 1, 32, 31 }), torch::zeros({ 1, 2, 32, 32 }), 1),
               c10::Error);
  EXPECT_THROW(block->forward(torch::zeros({ 1, 1, 32, 32 }), torch::zeros({ 1, 1, 32, 32 }), torch::zeros({ 1, 1, 32, 32 }), 1),
               c10::Error);
}
