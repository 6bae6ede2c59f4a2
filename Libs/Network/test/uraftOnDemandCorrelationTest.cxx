#include "uraftCorrelationPyramid.h"
#include "uraftFlowEstimator.h"
#include "uraftOnDemandCorrelation.h"
#include "uraftRAFT.h"

#include <gtest/gtest.h>

using namespace uraft;

namespace
{

/** Lookup coordinates around every pixel: fractional shifts of a few pixels, some far outside the map. */
torch::Tensor
ShiftedCoordinates(int64_t batch, int64_t height, int64_t width, double scale)
{
  auto origin = CoordinateGrid(batch, height, width, torch::TensorOptions().dtype(torch::kFloat));
  auto coordinates = origin + scale * torch::randn({ batch, 2, height, width });
  coordinates.select(1, 0).select(1, 0).fill_(-5.5f); // first row looks left of the map
  coordinates.select(1, 1).select(2, 1).fill_(static_cast<float>(height) + 3.25f); // second column looks below it
  return coordinates;
}

double
MaximumDifference(const torch::Tensor & a, const torch::Tensor & b)
{
  return (a - b).abs().max().item<double>();
}

} // namespace

TEST(OnDemandCorrelation, LookupEqualsTheAllPairsPyramid)
{
  torch::manual_seed(3);
  struct Case
  {
    int64_t batch, dimension, height, width;
    int levels, radius;
    double chunkBytes;
  };
  // Odd sizes (pooling drops the last row/column), one and several chunks, both variants' radii.
  for (const auto & c : { Case{ 2, 32, 13, 10, 4, 3, 1.0 }, Case{ 1, 64, 16, 24, 4, 4, 1.0e9 },
                          Case{ 1, 128, 20, 20, 3, 3, 2.0e5 } })
  {
    auto fixed = torch::randn({ c.batch, c.dimension, c.height, c.width });
    auto moving = torch::randn({ c.batch, c.dimension, c.height, c.width });
    const CorrelationPyramid allPairs(fixed, moving, c.levels, c.radius);
    const OnDemandCorrelation onDemand(fixed, moving, c.levels, c.radius, c.chunkBytes);
    auto coordinates = ShiftedCoordinates(c.batch, c.height, c.width, 3.0);
    auto expected = allPairs.Lookup(coordinates);
    auto actual = onDemand.Lookup(coordinates);
    ASSERT_EQ(actual.sizes(), expected.sizes());
    EXPECT_LT(MaximumDifference(actual, expected), 1e-4 * (1.0 + expected.abs().max().item<double>()))
      << c.height << "x" << c.width << ", " << onDemand.RowsPerChunk() << " rows per chunk";
  }
}

TEST(OnDemandCorrelation, SmallChunksGiveTheSameLookup)
{
  torch::manual_seed(4);
  auto fixed = torch::randn({ 1, 16, 11, 9 });
  auto moving = torch::randn({ 1, 16, 11, 9 });
  const OnDemandCorrelation oneChunk(fixed, moving, 2, 2, 1.0e9);
  const OnDemandCorrelation rowByRow(fixed, moving, 2, 2, 1.0);
  EXPECT_EQ(oneChunk.RowsPerChunk(), 11);
  EXPECT_EQ(rowByRow.RowsPerChunk(), 1);
  auto coordinates = ShiftedCoordinates(1, 11, 9, 2.0);
  EXPECT_LT(MaximumDifference(oneChunk.Lookup(coordinates), rowByRow.Lookup(coordinates)), 1e-6);
}

TEST(OnDemandCorrelation, GradientsWithRespectToTheFeaturesAgree)
{
  torch::manual_seed(5);
  auto fixedA = torch::randn({ 1, 8, 12, 12 }, torch::requires_grad());
  auto movingA = torch::randn({ 1, 8, 12, 12 }, torch::requires_grad());
  auto fixedB = fixedA.detach().clone().requires_grad_(true);
  auto movingB = movingA.detach().clone().requires_grad_(true);
  auto coordinates = ShiftedCoordinates(1, 12, 12, 2.0);
  auto weights = torch::randn({ 1, 3 * 25, 12, 12 });
  (CorrelationPyramid(fixedA, movingA, 3, 2).Lookup(coordinates) * weights).sum().backward();
  (OnDemandCorrelation(fixedB, movingB, 3, 2, 1.0).Lookup(coordinates) * weights).sum().backward();
  EXPECT_LT(MaximumDifference(fixedA.grad(), fixedB.grad()), 1e-4);
  EXPECT_LT(MaximumDifference(movingA.grad(), movingB.grad()), 1e-4);
}

TEST(OnDemandCorrelation, InferenceAndAutogradPathsAgree)
{
  // Without autograd the lookup runs one fused pass; with features that need gradients, tensor operations.
  torch::manual_seed(7);
  for (int radius : { 3, 4 })
  {
    auto fixed = torch::randn({ 2, 24, 17, 14 });
    auto moving = torch::randn({ 2, 24, 17, 14 });
    auto coordinates = ShiftedCoordinates(2, 17, 14, 4.0);
    torch::Tensor inference;
    {
      torch::NoGradGuard noGrad;
      inference = OnDemandCorrelation(fixed, moving, 4, radius, 2.0e4).Lookup(coordinates);
    }
    auto autograd =
      OnDemandCorrelation(fixed.clone().requires_grad_(true), moving, 4, radius, 2.0e4).Lookup(coordinates);
    ASSERT_TRUE(autograd.requires_grad());
    EXPECT_LT(MaximumDifference(inference, autograd.detach()), 1e-4);
  }
}

TEST(OnDemandCorrelation, MemoryGrowsLinearly)
{
  const auto small = OnDemandCorrelation::MemoryBytes(1, 64, 64, 128, 4, 3);
  const auto large = OnDemandCorrelation::MemoryBytes(1, 128, 128, 128, 4, 3);
  EXPECT_LT(large / small, 4.5);
  EXPECT_GT(CorrelationPyramid::MemoryBytes(1, 128, 128, 4) / CorrelationPyramid::MemoryBytes(1, 64, 64, 4), 15.9);
  EXPECT_LT(large, CorrelationPyramid::MemoryBytes(1, 128, 128, 4) / 20.0);
}

TEST(CorrelationMode, NamesRoundTripAndAutoSwitchesAtTheThreshold)
{
  for (auto mode : { CorrelationMode::Auto, CorrelationMode::AllPairs, CorrelationMode::OnDemand })
  {
    EXPECT_EQ(ParseCorrelationMode(ToString(mode)), mode);
  }
  EXPECT_THROW(ParseCorrelationMode("sparse"), std::invalid_argument);
  EXPECT_FALSE(UsesOnDemandCorrelation(CorrelationMode::Auto, 32, 32));
  EXPECT_FALSE(UsesOnDemandCorrelation(CorrelationMode::Auto, 64, 63));
  EXPECT_TRUE(UsesOnDemandCorrelation(CorrelationMode::Auto, 64, 64));
  EXPECT_TRUE(UsesOnDemandCorrelation(CorrelationMode::OnDemand, 8, 8));
  EXPECT_FALSE(UsesOnDemandCorrelation(CorrelationMode::AllPairs, 128, 128));
  // A single refinement iteration looks the correlation up once: on demand is cheaper at any size.
  EXPECT_TRUE(UsesOnDemandCorrelation(CorrelationMode::Auto, 32, 32, 1));
  EXPECT_FALSE(UsesOnDemandCorrelation(CorrelationMode::Auto, 32, 32, 2));
  EXPECT_FALSE(UsesOnDemandCorrelation(CorrelationMode::AllPairs, 32, 32, 1));
}

TEST(OnDemandCorrelation, RAFTForwardAgreesBetweenModes)
{
  for (auto variant : { RAFTVariant::Small, RAFTVariant::Full })
  {
    torch::manual_seed(6);
    RAFT model(RAFTConfiguration::For(variant));
    model->eval();
    torch::NoGradGuard noGrad;
    auto fixed = torch::randn({ 1, 1, 64, 72 });
    auto moving = torch::roll(fixed, { 2, -1 }, { 2, 3 }) + 0.1 * torch::randn({ 1, 1, 64, 72 });
    EXPECT_EQ(model->GetCorrelationMode(), CorrelationMode::Auto);
    model->SetCorrelationMode(CorrelationMode::AllPairs);
    auto allPairs = model->forward(fixed, moving, 4, {}, false);
    model->SetCorrelationMode(CorrelationMode::OnDemand);
    auto onDemand = model->forward(fixed, moving, 4, {}, false);
    const double scale = 1.0 + allPairs.flows.back().abs().max().item<double>();
    EXPECT_LT(MaximumDifference(allPairs.flows.back(), onDemand.flows.back()), 1e-3 * scale) << ToString(variant);
    EXPECT_LT(MaximumDifference(allPairs.lowResolutionFlow, onDemand.lowResolutionFlow), 1e-3 * scale);
  }
}

TEST(OnDemandCorrelation, FlowEstimatorMemoryGuardFollowsTheMode)
{
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  model.metadata.iterations = 2;
  FlowEstimator estimator(model);
  estimator.SetPrecision(InferencePrecision::Float32); // both modes agree to float rounding, not bfloat16's
  estimator.SetMemoryBudget(200e6);
  estimator.SetCorrelationMode(CorrelationMode::AllPairs);
  EXPECT_GT(estimator.CorrelationMemoryBytes(1024, 1024), 1e9);
  EXPECT_THROW(estimator.Estimate(torch::rand({ 1024, 1024 }), torch::rand({ 1024, 1024 })), std::runtime_error);
  estimator.SetCorrelationMode(CorrelationMode::OnDemand);
  EXPECT_LT(estimator.CorrelationMemoryBytes(1024, 1024), 200e6);
  estimator.SetCorrelationMode(CorrelationMode::Auto);
  EXPECT_LT(estimator.CorrelationMemoryBytes(1024, 1024), 200e6);
  EXPECT_EQ(estimator.CorrelationMemoryBytes(256, 256),
            CorrelationPyramid::MemoryBytes(1, 32, 32, model.network->Configuration().correlationLevels));
  // A single iteration computes on demand at any size.
  estimator.SetIterations(1);
  const auto & configuration = model.network->Configuration();
  EXPECT_EQ(estimator.CorrelationMemoryBytes(256, 256),
            OnDemandCorrelation::MemoryBytes(1, 32, 32, configuration.featureDimension, configuration.correlationLevels,
                                             configuration.correlationRadius));
  estimator.SetIterations(0);
  // Both modes give one flow on a small frame.
  auto fixed = torch::rand({ 64, 64 }) * 255;
  auto moving = torch::rand({ 64, 64 }) * 255;
  estimator.SetCorrelationMode(CorrelationMode::AllPairs);
  auto allPairs = estimator.Estimate(fixed, moving);
  estimator.SetCorrelationMode(CorrelationMode::OnDemand);
  auto onDemand = estimator.Estimate(fixed, moving);
  EXPECT_LT(MaximumDifference(allPairs, onDemand), 1e-3 * (1.0 + allPairs.abs().max().item<double>()));
}
