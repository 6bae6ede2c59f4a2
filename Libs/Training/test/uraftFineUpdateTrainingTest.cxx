#include "uraftFineUpdateTraining.h"

#include "uraftImagePreprocessing.h"
#include "uraftShiftedTexture.h"

#include <gtest/gtest.h>

using namespace uraft;

namespace
{

/** Pairs of ShiftedTexture whose "network" field is zero: all of the motion is left to the fine update. */
FineUpdatePool
UnregisteredPool(int batches, std::mt19937_64 & random)
{
  std::vector<FineUpdatePool> pools;
  for (int i = 0; i < batches; ++i)
  {
    const auto sample = ShiftedTexture(random);
    pools.push_back({ NormalizeIntensity(sample.fixed), NormalizeIntensity(sample.moving), torch::zeros_like(sample.trueFlow),
                      sample.trueFlow });
  }
  return ConcatenateFineUpdatePools(pools);
}

} // namespace

TEST(FineUpdateTraining, TheSequenceLossWeighsLaterIterationsMoreAndIsZeroAtTheTruth)
{
  const auto truth = torch::ones({ 1, 2, 40, 40 });
  EXPECT_NEAR(FineUpdateSequenceLoss({ truth, truth }, truth, 0.8, 8).item<double>(), 0.0, 5e-3);
  const auto off = truth + torch::tensor({ 3.0F, 4.0F }).view({ 1, 2, 1, 1 }); // 5 px away
  EXPECT_NEAR(FineUpdateSequenceLoss({ off, truth }, truth, 0.8, 8).item<double>(), 0.8 * 5.0, 1e-3);
  EXPECT_NEAR(FineUpdateSequenceLoss({ truth, off }, truth, 0.8, 8).item<double>(), 5.0, 1e-3);
  // Only the interior counts.
  auto border = truth.clone();
  border.slice(2, 0, 8).fill_(100.0);
  EXPECT_NEAR(FineUpdateSequenceLoss({ border }, truth, 0.8, 8).item<double>(), 0.0, 1e-3);
}

TEST(FineUpdateTraining, LearnsASubPixelShiftTheFieldMissedAndIsReproducible)
{
  std::mt19937_64 random(7);
  const auto training = UnregisteredPool(8, random);
  const auto validation = UnregisteredPool(2, random);
  FineUpdateTrainingOptions options;
  options.steps = 300;
  options.batchSize = 4;
  options.cropSize = 48;
  options.iterations = 2;
  options.learningRate = 5e-3;
  const auto train = [&] {
    torch::manual_seed(1);
    FineUpdateBlock block;
    const auto last = TrainFineUpdate(block, training, validation, options);
    return std::make_pair(last, block);
  };
  auto [last, block] = train();
  const double before = FineUpdateError(block, validation, 0);
  EXPECT_NEAR(before, std::hypot(1.5, 1.0), 1e-3);
  EXPECT_LT(last.validationError, 0.5 * before);
  EXPECT_NEAR(FineUpdateError(block, validation, options.iterations), last.validationError, 1e-6);
  EXPECT_FALSE(block->is_training());
  auto [again, secondBlock] = train();
  EXPECT_DOUBLE_EQ(again.validationError, last.validationError);
}

TEST(FineUpdateTraining, CropsThatDoNotFitThePoolAreRefused)
{
  std::mt19937_64 random(8);
  const auto pool = UnregisteredPool(1, random);
  FineUpdateBlock block;
  FineUpdateTrainingOptions options;
  options.cropSize = 96; // the pool's pairs are 64 px
  EXPECT_THROW(TrainFineUpdate(block, pool, {}, options), std::invalid_argument);
  EXPECT_THROW(TrainFineUpdate(block, FineUpdatePool{}, {}, options), std::invalid_argument);
}
