#include "uraftCorrelationPyramid.h"
#include "uraftRAFT.h"

#include <gtest/gtest.h>

using namespace uraft;

TEST(RAFT, ParameterCountsMatchThePublishedVariants)
{
  RAFT small(RAFTConfiguration::For(RAFTVariant::Small));
  RAFT full(RAFTConfiguration::For(RAFTVariant::Full));
  // RAFT-small has 0.99 M and RAFT 5.26 M parameters for RGB input; one input channel removes a few hundred.
  EXPECT_NEAR(small->NumberOfParameters() / 1e6, 0.99, 0.05);
  EXPECT_NEAR(full->NumberOfParameters() / 1e6, 5.26, 0.10);
}

TEST(RAFT, ForwardGivesFullResolutionFlowPerIteration)
{
  for (auto variant : { RAFTVariant::Small, RAFTVariant::Full })
  {
    torch::manual_seed(0);
    RAFT model(RAFTConfiguration::For(variant));
    model->eval();
    torch::NoGradGuard noGrad;
    auto fixed = torch::randn({ 2, 1, 64, 80 });
    auto moving = torch::randn({ 2, 1, 64, 80 });
    auto prediction = model(fixed, moving, 3);
    ASSERT_EQ(prediction.flows.size(), 3u);
    EXPECT_EQ(prediction.flows.back().sizes(), (std::vector<int64_t>{ 2, 2, 64, 80 }));
    EXPECT_EQ(prediction.lowResolutionFlow.sizes(), (std::vector<int64_t>{ 2, 2, 8, 10 }));
    EXPECT_TRUE(torch::isfinite(prediction.flows.back()).all().item<bool>());
  }
}

TEST(RAFT, RejectsSizesThatAreNotMultiplesOfEight)
{
  RAFT model(RAFTConfiguration::For(RAFTVariant::Small));
  EXPECT_THROW(model(torch::randn({ 1, 1, 60, 64 }), torch::randn({ 1, 1, 60, 64 }), 1), c10::Error);
}

TEST(RAFT, RunsEveryIterationAndKeepsTheLastFlowUnlessAskedForAll)
{
  torch::manual_seed(0);
  RAFT model(RAFTConfiguration::For(RAFTVariant::Small));
  model->eval();
  torch::NoGradGuard noGrad;
  auto image = torch::randn({ 1, 1, 64, 64 });
  auto last = model->forward(image, image, 3, {}, false);
  EXPECT_EQ(last.iterationsRun, 3);
  EXPECT_EQ(last.flows.size(), 1u);
  auto all = model->forward(image, image, 3, {}, true);
  EXPECT_EQ(all.flows.size(), 3u);
  EXPECT_TRUE(torch::allclose(all.flows.back(), last.flows.back(), 1e-5, 1e-5));
}

TEST(RAFT, WarmStartFlowIsTheStartingEstimate)
{
  auto flow = torch::full({ 1, 2, 64, 64 }, 4.0);
  auto low = DownsampleFlow(flow);
  EXPECT_EQ(low.sizes(), (std::vector<int64_t>{ 1, 2, 8, 8 }));
  EXPECT_NEAR(low.mean().item<double>(), 0.5, 1e-6);
}

TEST(CorrelationPyramid, CentreOfTheWindowIsTheScaledDotProduct)
{
  torch::manual_seed(1);
  auto a = torch::randn({ 1, 16, 8, 8 });
  auto b = torch::randn({ 1, 16, 8, 8 });
  CorrelationPyramid pyramid(a, b, 2, 1);
  auto lookup = pyramid.Lookup(CoordinateGrid(1, 8, 8, a.options()));
  ASSERT_EQ(lookup.sizes(), (std::vector<int64_t>{ 1, 2 * 9, 8, 8 }));
  // Window index 4 is the centre (dx = dy = 0) of level 0.
  auto expected = (a * b).sum(1) / 4.0;
  EXPECT_TRUE(torch::allclose(lookup.select(1, 4), expected[0], 1e-4, 1e-5));
  // Neighbour to the right (dx = +1, dy = 0) is window index 5.
  auto shifted = (a.slice(3, 0, 7) * b.slice(3, 1, 8)).sum(1) / 4.0;
  EXPECT_TRUE(torch::allclose(lookup.select(1, 5).slice(2, 0, 7), shifted[0], 1e-4, 1e-5));
}

TEST(CorrelationPyramid, CoarseLevelsEqualThePooledVolume)
{
  torch::manual_seed(2);
  auto a = torch::randn({ 1, 16, 8, 8 });
  auto b = torch::randn({ 1, 16, 8, 8 });
  const auto pooled = torch::nn::functional::avg_pool2d(AllPairsCorrelation(a, b).reshape({ 64, 1, 8, 8 }),
                                                        torch::nn::functional::AvgPool2dFuncOptions(2).stride(2));
  // Every fixed pixel looks up moving position x = 2, y = 4: cell (1, 2) of level 1, whose window centre is index 9 + 4.
  auto coordinates = torch::stack({ torch::full({ 8, 8 }, 2.0), torch::full({ 8, 8 }, 4.0) }).unsqueeze(0);
  const auto lookup = CorrelationPyramid(a, b, 2, 1).Lookup(coordinates);
  const auto expected = pooled.index({ torch::indexing::Slice(), 0, 2, 1 }).reshape({ 8, 8 });
  EXPECT_TRUE(torch::allclose(lookup.select(1, 13)[0], expected, 1e-4, 1e-5));
}

TEST(CorrelationPyramid, MemoryGrowsWithTheSquareOfThePixelCount)
{
  const double small = CorrelationPyramid::MemoryBytes(1, 32, 32, 4);
  const double large = CorrelationPyramid::MemoryBytes(1, 64, 64, 4);
  EXPECT_NEAR(large / small, 16.0, 1e-9);
}
