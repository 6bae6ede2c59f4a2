#include "uraftSpatialTransformer.h"

#include <gtest/gtest.h>

using namespace uraft;

TEST(SpatialTransformer, FollowsTheITKConvention)
{
  // out(x) = moving(x + u(x)): a flow of +3 px in x reads the moving image three columns to the right.
  auto moving = torch::arange(16 * 20, torch::kFloat).view({ 1, 1, 16, 20 });
  auto flow = torch::zeros({ 1, 2, 16, 20 });
  flow.select(1, 0).fill_(3.0);
  flow.select(1, 1).fill_(-2.0);
  auto warped = WarpImage(moving, flow);
  auto inside = warped.slice(2, 2, 16).slice(3, 0, 17);
  auto expected = moving.slice(2, 0, 14).slice(3, 3, 20);
  EXPECT_TRUE(torch::allclose(inside, expected, 1e-4, 1e-3));
}

TEST(SpatialTransformer, ZeroFlowIsIdentityAndHalfPixelInterpolates)
{
  auto moving = torch::rand({ 2, 1, 8, 8 });
  EXPECT_TRUE(torch::allclose(WarpImage(moving, torch::zeros({ 2, 2, 8, 8 })), moving, 1e-5, 1e-6));
  auto flow = torch::zeros({ 2, 2, 8, 8 });
  flow.select(1, 0).fill_(0.5);
  auto warped = WarpImage(moving, flow);
  auto expected = 0.5 * (moving.slice(3, 0, 7) + moving.slice(3, 1, 8));
  EXPECT_TRUE(torch::allclose(warped.slice(3, 0, 7), expected, 1e-5, 1e-6));
}

TEST(SpatialTransformer, IsDifferentiableInTheFlow)
{
  auto moving = torch::rand({ 1, 1, 8, 8 });
  auto flow = torch::full({ 1, 2, 8, 8 }, 0.3, torch::requires_grad());
  WarpImage(moving, flow).sum().backward();
  EXPECT_GT(flow.grad().abs().sum().item<double>(), 0.0);
}

TEST(SpatialTransformer, InsideFrameMaskDropsWhatTheFlowTakesOutOfTheFrame)
{
  auto flow = torch::zeros({ 1, 2, 16, 20 });
  flow.select(1, 0).fill_(5.0); // the last 5 columns look beyond the right edge
  const auto mask = InsideFrameMask(flow);
  EXPECT_EQ(mask.sum().item<double>(), 16.0 * 15.0);
  EXPECT_EQ(mask[0][0][3][14].item<double>(), 1.0);
  EXPECT_EQ(mask[0][0][3][15].item<double>(), 0.0);
}
