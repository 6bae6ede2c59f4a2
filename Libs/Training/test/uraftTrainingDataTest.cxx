#include "uraftSpatialTransformer.h"
#include "uraftTrainingData.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace uraft;

namespace
{

double
Correlation(const torch::Tensor & a, const torch::Tensor & b)
{
  auto x = a.flatten() - a.mean();
  auto y = b.flatten() - b.mean();
  return ((x * y).sum() / (x.norm() * y.norm())).item<double>();
}

} // namespace

TEST(SimulatedPairs, TrueFlowWarpsTheMovingImageOntoTheFixedOne)
{
  SimulatedPairOptions options;
  options.size = 96;
  options.maximumOutOfPlane = 0.0;
  double before = 0.0, after = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
  {
    const auto sample = SimulatePair(options, seed);
    ASSERT_EQ(sample.fixed.sizes(), (std::vector<int64_t>{ 1, 1, 96, 96 }));
    ASSERT_EQ(sample.trueFlow.sizes(), (std::vector<int64_t>{ 1, 2, 96, 96 }));
    // Compare away from the border, where the warp reads outside the image.
    auto inner = [](const torch::Tensor & t) { return t.slice(2, 16, 80).slice(3, 16, 80); };
    before += Correlation(inner(sample.fixed), inner(sample.moving));
    after += Correlation(inner(sample.fixed), inner(WarpImage(sample.moving, sample.trueFlow)));
  }
  EXPECT_GT(after / 3, 0.8);
  EXPECT_GT(after - before, 0.1);
}

TEST(SimulatedPairs, AreDeterministicAndHeldOutSeedsAreSmall)
{
  SimulatedPairOptions options;
  options.size = 64;
  const auto a = SimulatePair(options, 7);
  const auto b = SimulatePair(options, 7);
  EXPECT_TRUE(torch::equal(a.moving, b.moving));
  EXPECT_TRUE(torch::equal(a.trueFlow, b.trueFlow));
  EXPECT_FALSE(torch::equal(a.moving, SimulatePair(options, 8).moving));
  EXPECT_THROW(MakeSimulatedValidationSet(options, 2, FirstTrainingSeed - 1), std::invalid_argument);
  options.batchSize = 2;
  std::mt19937_64 random(3);
  const auto batch = MakeSimulatedPairSource(options)(random);
  EXPECT_EQ(batch.fixed.size(0), 2);
}

TEST(SequencePairs, CropFramesInsideTheImagedArea)
{
  ImageSequence sequence;
  for (int t = 0; t < 5; ++t)
  {
    auto frame = ImageType::New();
    ImageType::SizeType size{ { 200, 150 } };
    frame->SetRegions(size);
    frame->Allocate();
    frame->FillBuffer(0.0f);
    // Bright content only in the left 120 columns; the rest is background.
    for (unsigned y = 0; y < 150; ++y)
    {
      for (unsigned x = 0; x < 120; ++x)
      {
        frame->SetPixel({ { x, y } }, 50.0f + static_cast<float>((x * 7 + y * 13 + t) % 100));
      }
    }
    sequence.frames.push_back(frame);
    sequence.timestamps.push_back(0.1 * t);
  }
  SequencePairOptions options;
  options.size = 64;
  options.batchSize = 3;
  options.maximumDownsampling = 1.5;
  const auto source = MakeSequencePairSource({ sequence }, options);
  std::mt19937_64 random(5);
  const auto batch = source(random);
  EXPECT_EQ(batch.fixed.sizes(), (std::vector<int64_t>{ 3, 1, 64, 64 }));
  EXPECT_FALSE(batch.trueFlow.defined());
  EXPECT_GT((batch.fixed > 2.0).to(torch::kFloat).mean().item<double>(), 0.8);
  EXPECT_THROW(MakeSequencePairSource(std::vector<ImageSequence>{}, options), std::invalid_argument);
}

TEST(KnownMotionPairs, ShrinkTheWholeImagedAreaAndWarpItByTheTrueFlow)
{
  ImageSequence sequence;
  for (int t = 0; t < 3; ++t)
  {
    auto frame = ImageType::New();
    frame->SetRegions(ImageType::SizeType{ { 200, 150 } });
    frame->Allocate();
    frame->FillBuffer(0.0f);
    for (unsigned y = 0; y < 150; ++y)
    {
      for (unsigned x = 40; x < 160; ++x)
      {
        frame->SetPixel({ { x, y } }, 80.0f + 60.0f * static_cast<float>(std::sin(0.2 * x + t) * std::cos(0.15 * y)));
      }
    }
    sequence.frames.push_back(frame);
    sequence.timestamps.push_back(0.1 * t);
  }
  KnownMotionPairOptions options;
  options.size = 64;
  options.motion.maximumDisplacement = 3.0;
  options.motion.correlationLength = 16.0;
  options.motion.speckleDecorrelation = 0.0;
  options.motion.gain = 1.0;
  const auto source = MakeKnownMotionPairSource({ sequence }, options);
  std::mt19937_64 random(4);
  const auto pair = source(random);
  EXPECT_EQ(pair.fixed.sizes(), (std::vector<int64_t>{ 1, 1, 64, 64 }));
  EXPECT_EQ(pair.trueFlow.sizes(), (std::vector<int64_t>{ 1, 2, 64, 64 }));
  EXPECT_NEAR(pair.trueFlow.pow(2).sum(1).sqrt().max().item<double>(), 3.0, 0.15);
  // The 150 x 120 area squared to 150 px: the content's columns keep their share of the pair.
  EXPECT_NEAR((pair.moving > 2.0).to(torch::kFloat).mean().item<double>(), 120.0 / 150.0, 0.05);
  // Without speckle or gain, the true flow warps the moving image onto the fixed one.
  const auto interior = [](const torch::Tensor & image) { return image.slice(2, 8, 56).slice(3, 16, 48); };
  const double before = (interior(pair.moving) - interior(pair.fixed)).abs().mean().item<double>();
  const double after =
    (interior(WarpImage(pair.moving, pair.trueFlow)) - interior(pair.fixed)).abs().mean().item<double>();
  EXPECT_LT(after, 0.2 * before);
  std::mt19937_64 same(4);
  EXPECT_TRUE(torch::equal(source(same).fixed, pair.fixed));
  options.size = 256;
  EXPECT_THROW(MakeKnownMotionPairSource({ sequence }, options), std::invalid_argument);
  EXPECT_THROW(MakeKnownMotionPairSource({}, options), std::invalid_argument);
}

TEST(BreathingPairs, PairEveryFrameWithTheFirstByItsTrueFlowDeterministically)
{
  BreathingPairOptions options;
  options.size = 64;
  options.frames = 10;
  const auto pairs = SimulateBreathingPairs(options, 12);
  ASSERT_EQ(pairs.size(), 9U);
  const TrainingSample * largest = &pairs.front();
  for (const auto & pair : pairs)
  {
    EXPECT_EQ(pair.fixed.sizes(), (std::vector<int64_t>{ 1, 1, 64, 64 }));
    EXPECT_EQ(pair.trueFlow.sizes(), (std::vector<int64_t>{ 1, 2, 64, 64 }));
    EXPECT_TRUE(torch::equal(pair.fixed, pairs.front().fixed));
    if (pair.trueFlow.abs().mean().item<double>() > largest->trueFlow.abs().mean().item<double>())
    {
      largest = &pair;
    }
  }
  // The true flow warps the most moved frame closer to the first one than it is.
  const auto interior = [](const torch::Tensor & image) { return image.slice(2, 8, 56).slice(3, 8, 56); };
  const double before = (interior(largest->moving) - interior(largest->fixed)).abs().mean().item<double>();
  const double after =
    (interior(WarpImage(largest->moving, largest->trueFlow)) - interior(largest->fixed)).abs().mean().item<double>();
  EXPECT_GT(largest->trueFlow.abs().max().item<double>(), 0.5);
  EXPECT_LT(after, before);
  const auto again = SimulateBreathingPairs(options, 12);
  EXPECT_TRUE(torch::equal(again.back().moving, pairs.back().moving));
  EXPECT_FALSE(torch::equal(SimulateBreathingPairs(options, 13).front().fixed, pairs.front().fixed));
}

TEST(MixSources, DrawsFromEverySourceByWeight)
{
  int first = 0, second = 0;
  SampleSource a = [&](std::mt19937_64 &) { ++first; return TrainingSample{}; };
  SampleSource b = [&](std::mt19937_64 &) { ++second; return TrainingSample{}; };
  auto mixed = MixSources({ { a, 3.0 }, { b, 1.0 } });
  std::mt19937_64 random(1);
  for (int i = 0; i < 400; ++i)
  {
    mixed(random);
  }
  EXPECT_NEAR(first / 400.0, 0.75, 0.08);
  EXPECT_THROW(MixSources({}), std::invalid_argument);
}
