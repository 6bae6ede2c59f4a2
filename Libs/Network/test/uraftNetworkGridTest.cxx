#include "uraftNetworkGrid.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace uraft;

TEST(NetworkGrid, PadsToAMultipleOfEightAndAtLeast64Pixels)
{
  const NetworkGrid grid(100, 70, 1.0);
  EXPECT_EQ(grid.ImageSize(), (std::array<int64_t, 2>{ 100, 70 }));
  EXPECT_EQ(grid.ScaledSize(), (std::array<int64_t, 2>{ 100, 70 }));
  EXPECT_EQ(grid.PaddedSize(), (std::array<int64_t, 2>{ 104, 72 }));
  EXPECT_EQ(NetworkGrid(40, 24, 1.0).PaddedSize(), (std::array<int64_t, 2>{ 64, 64 }));
  EXPECT_EQ(NetworkGrid(256, 256, 1.0).PaddedSize(), (std::array<int64_t, 2>{ 256, 256 }));
}

TEST(NetworkGrid, ScalesButNeverShrinksBelowTheMinimum)
{
  EXPECT_EQ(NetworkGrid(256, 200, 0.5).ScaledSize(), (std::array<int64_t, 2>{ 128, 100 }));
  EXPECT_EQ(NetworkGrid(20, 40, 0.25).ScaledSize(), (std::array<int64_t, 2>{ 16, 16 }));
  EXPECT_EQ(NetworkGrid(20, 40, 2.0).ScaledSize(), (std::array<int64_t, 2>{ 40, 80 }));
  EXPECT_THROW(NetworkGrid(15, 64, 1.0), std::runtime_error);
}

TEST(NetworkGrid, ImagesArePaddedByReplication)
{
  const NetworkGrid grid(20, 30, 1.0);
  const auto images = torch::rand({ 1, 1, 20, 30 });
  const auto padded = grid.Pad(grid.Resample(images));
  ASSERT_EQ(padded.sizes(), (std::vector<int64_t>{ 1, 1, 64, 64 }));
  EXPECT_TRUE(torch::equal(padded.slice(2, 0, 20).slice(3, 0, 30), images));
  EXPECT_TRUE(torch::equal(padded[0][0][63].slice(0, 0, 30), images[0][0][19])); // the last row, replicated
}

TEST(NetworkGrid, AFlowComesBackFromTheNetworkAsItWent)
{
  // A uniform flow keeps its motion through the scaled and padded grid: half the pixels, half the vectors.
  const NetworkGrid grid(96, 128, 0.5);
  auto flows = torch::zeros({ 1, 2, 96, 128 });
  flows[0][0].fill_(3.0);
  flows[0][1].fill_(-2.0);
  const auto network = grid.FlowsToNetwork(flows);
  ASSERT_EQ(network.sizes(), (std::vector<int64_t>{ 1, 2, 64, 64 }));
  EXPECT_NEAR(network[0][0].mean().item<double>(), 1.5, 1e-5);
  EXPECT_NEAR(network[0][1].mean().item<double>(), -1.0, 1e-5);
  EXPECT_TRUE(torch::allclose(grid.FlowsFromNetwork(network), flows, 1e-5, 1e-5));
}
