#include "uraftConfidenceTraining.h"

#include "uraftSpatialTransformer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

using namespace uraft;

} // namespace

TEST(ExpectedErrorLoss, IsLowestAtTheTrueErrorAndIgnoresMaskedPixels)
{
  const auto error = torch::full({ 1, 1, 8, 8 }, 0.5);
  const auto mask = torch::ones({ 1, 1, 8, 8 });
  const auto at = [&](double b) { return ExpectedErrorLoss(torch::full({ 1, 1, 8, 8 }, b), error, mask).item<double>(); };
  EXPECT_NEAR(at(0.5), std::log(0.5) + 1.0, 1e-6);
  EXPECT_LT(at(0.5), at(0.4));
  EXPECT_LT(at(0.5), at(0.6));
  auto outlier = error.clone();
  outlier[0][0][0][0] = 100.0;
  auto masked = mask.clone();
  masked[0][0][0][0] = 0.0;
  EXPECT_NEAR(ExpectedErrorLoss(torch::full({ 1, 1, 8, 8 }, 0.5), outlier, masked).item<double>(), at(0.5), 1e-6);
}

TEST(WarpedPairs, AreTheImageAndItsWarpByTheTrueFlow)
{
  torch::manual_seed(1);
  const auto images = torch::rand({ 2, 1, 48, 48 }) * 255.0;
  WarpedPairOptions exact;
  exact.speckle = 0.0;
  exact.gainRange = 0.0;
  std::mt19937_64 random(4);
  const auto pair = WarpedPairs(images, exact, random);
  ASSERT_EQ(pair.trueFlow.sizes(), (std::vector<int64_t>{ 2, 2, 48, 48 }));
  EXPECT_TRUE(torch::allclose(pair.moving, images));
  EXPECT_TRUE(torch::allclose(pair.fixed, WarpImage(images, pair.trueFlow)));
  EXPECT_LE(pair.trueFlow.abs().max().item<double>(), exact.maximumAmplitude + 1e-6);
  EXPECT_GT(pair.trueFlow.abs().max().item<double>(), 0.0);

  std::mt19937_64 first(9), second(9);
  const auto a = WarpedPairs(images, WarpedPairOptions{}, first);
  const auto b = WarpedPairs(images, WarpedPairOptions{}, second);
  EXPECT_TRUE(torch::equal(a.fixed, b.fixed)); // reproducible for a seed, noise included
  EXPECT_TRUE(torch::equal(a.moving, b.moving));
}

TEST(TrainConfidenceNetwork, LearnsAnErrorThatFollowsTheEvidence)
{
  // The error grows with the forward-backward mismatch, which varies in blocks as real mismatches do: the trained
  // network must say so.
  torch::manual_seed(2);
  const auto makePool = [](int64_t n) {
    ConfidencePool pool;
    pool.evidence = torch::randn({ n, ConfidenceEvidenceChannels, 32, 32 });
    const auto mismatch = torch::rand({ n, 1, 4, 4 }) * 2.0;
    pool.evidence.slice(1, 3, 4).copy_(torch::nn::functional::interpolate(
      mismatch, torch::nn::functional::InterpolateFuncOptions().size(std::vector<int64_t>{ 32, 32 }).mode(torch::kNearest)));
    pool.error = 0.05 + pool.evidence.slice(1, 3, 4);
    pool.mask = torch::ones({ n, 1, 32, 32 });
    return pool;
  };
  const auto training = makePool(16);
  const auto validation = makePool(4);
  ConfidenceNetwork network;
  const double before = ConfidenceLoss(network, validation);
  ConfidenceTrainingOptions options;
  options.steps = 300;
  options.batchSize = 4;
  options.learningRate = 3e-3;
  int64_t calls = 0;
  const auto last = TrainConfidenceNetwork(network, training, validation, options,
                                           [&calls](const ConfidenceTrainingProgress &) { ++calls; });
  EXPECT_EQ(calls, 300);
  EXPECT_EQ(last.step, 300);
  EXPECT_NEAR(last.validationLoss, ConfidenceLoss(network, validation), 1e-5);
  // The best any network can do is to give each pixel its own error.
  const double best = ExpectedErrorLoss(validation.error, validation.error, validation.mask).item<double>();
  EXPECT_LT(last.validationLoss, before);
  EXPECT_LT(last.validationLoss - best, 0.5 * (before - best)) << "before " << before << ", best " << best;
  torch::NoGradGuard noGradient;
  const auto predicted = network->forward(validation.evidence).flatten();
  const auto truth = validation.error.flatten();
  const auto centred = [](const torch::Tensor & x) { return x - x.mean(); };
  const double correlation = (centred(predicted) * centred(truth)).sum().item<double>() /
                             (centred(predicted).norm() * centred(truth).norm()).item<double>();
  EXPECT_GT(correlation, 0.8);
  EXPECT_THROW(TrainConfidenceNetwork(network, ConfidencePool{}, validation, options), std::invalid_argument);
}
