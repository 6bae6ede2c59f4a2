// The shipped confidence model on pairs it never saw, beside an untrained control: a figure the control reaches
// too would be the evidence's, not what the model learned.

#include "uraftConfidenceRegistrations.h"
#include "uraftModelFile.h"
#include "uraftRegistrationMethods.h"
#include "uraftTrainingData.h"

#include <gtest/gtest.h>

#include <iostream>

namespace
{

using namespace uraft;

/** Spearman's rho of the expected errors and the true ones over the masked pixels (no ties among real values). */
double
RankCorrelation(const torch::Tensor & expected, const torch::Tensor & error, const torch::Tensor & mask)
{
  const auto inside = mask.flatten() > 0.5;
  const auto rank = [&inside](const torch::Tensor & values) {
    return values.flatten().index({ inside }).argsort().argsort().to(torch::kDouble);
  };
  const auto a = rank(expected), b = rank(error);
  const auto x = a - a.mean(), y = b - b.mean();
  return ((x * y).sum() / (x.norm() * y.norm())).item<double>();
}

/** Mean true error of the half of the pixels with the lowest expected error, over that of the other half. */
double
ConfidentHalfRatio(const torch::Tensor & expected, const torch::Tensor & error, const torch::Tensor & mask)
{
  const auto inside = mask.flatten() > 0.5;
  const auto order = expected.flatten().index({ inside }).argsort();
  const auto sorted = error.flatten().index({ inside }).index({ order });
  const int64_t half = sorted.size(0) / 2;
  return (sorted.slice(0, 0, half).mean() / sorted.slice(0, half).mean()).item<double>();
}

} // namespace

TEST(ConfidenceModelQuality, RanksTheErrorsOfHeldOutPairsWhereAnUntrainedNetworkDoesNot)
{
  const auto file = ShippedModelPath(ShippedConfidenceModelFileName);
  ASSERT_FALSE(file.empty()) << ShippedConfidenceModelFileName << " is not beside the shipped models";
  auto shipped = LoadConfidenceModel(file).network;
  torch::manual_seed(0);
  ConfidenceNetwork control;
  control->eval();

  // Held out: simulated seeds below FirstTrainingSeed, and their fixed images warped, as training draws neither.
  RegistrationMethodSettings settings;
  settings.uraft.threads = 2;
  const auto method = CreateRegistrationMethod("uraft", settings);
  SimulatedPairOptions options;
  options.size = 128;
  std::mt19937_64 random(11);
  std::vector<ConfidencePool> pools;
  for (const auto & pair : MakeSimulatedValidationSet(options, 4, 101))
  {
    pools.push_back(RegisterForConfidence(*method, pair));
    pools.push_back(RegisterForConfidence(*method, WarpedPairs(pair.fixed, WarpedPairOptions{}, random)));
  }
  const auto pool = ConcatenatePools(pools);
  torch::NoGradGuard noGradient;
  const auto learned = shipped->forward(pool.evidence);
  const auto untrained = control->forward(pool.evidence);
  const double rho = RankCorrelation(learned, pool.error, pool.mask);
  const double controlRho = RankCorrelation(untrained, pool.error, pool.mask);
  const double ratio = ConfidentHalfRatio(learned, pool.error, pool.mask);
  std::cout << "rank correlation with the true error: shipped " << rho << ", untrained " << controlRho
            << "; confident half's error over the rest's " << ratio << ", untrained "
            << ConfidentHalfRatio(untrained, pool.error, pool.mask) << "\n";
  EXPECT_GT(rho, 0.5);
  EXPECT_GT(rho, controlRho + 0.2);
  EXPECT_LT(ratio, 0.5);
}
