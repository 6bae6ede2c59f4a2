#include "uraftFineUpdateTraining.h"

#include "uraftFlowEstimator.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace uraft
{
namespace
{

constexpr int64_t Margin = 8;

torch::Tensor
MeanInteriorError(const torch::Tensor & flow, const torch::Tensor & trueFlow, int64_t margin)
{
  const auto error = (flow - trueFlow).pow(2).sum(1).add(1e-6).sqrt();
  return error.slice(1, margin, error.size(1) - margin).slice(2, margin, error.size(2) - margin).mean();
}

} // namespace

FineUpdatePool
RegisterForFineUpdate(FlowEstimator & estimator, const TrainingSample & labelled)
{
  if (!labelled.trueFlow.defined())
  {
    throw std::invalid_argument("the fine update learns from labelled pairs");
  }
  estimator.SetFineUpdateIterations(0);
  const auto & normalization = estimator.GetModel().metadata.normalization;
  FineUpdatePool pool;
  std::vector<torch::Tensor> flows;
  for (int64_t i = 0; i < labelled.fixed.size(0); ++i)
  {
    flows.push_back(estimator.Estimate(labelled.fixed[i][0], labelled.moving[i][0]).unsqueeze(0));
  }
  pool.fixed = NormalizeIntensity(labelled.fixed.to(torch::kFloat), normalization);
  pool.moving = NormalizeIntensity(labelled.moving.to(torch::kFloat), normalization);
  pool.flow = torch::cat(flows).to(torch::kFloat);
  pool.trueFlow = labelled.trueFlow.to(torch::kFloat);
  return pool;
}

FineUpdatePool
ConcatenateFineUpdatePools(const std::vector<FineUpdatePool> & pools)
{
  std::vector<torch::Tensor> fixed, moving, flow, trueFlow;
  for (const auto & pool : pools)
  {
    fixed.push_back(pool.fixed);
    moving.push_back(pool.moving);
    flow.push_back(pool.flow);
    trueFlow.push_back(pool.trueFlow);
  }
  return { torch::cat(fixed), torch::cat(moving), torch::cat(flow), torch::cat(trueFlow) };
}

torch::Tensor
FineUpdateSequenceLoss(const std::vector<torch::Tensor> & flows, const torch::Tensor & trueFlow, double gamma,
                       int64_t margin)
{
  auto loss = torch::zeros({}, trueFlow.options());
  for (size_t i = 0; i < flows.size(); ++i)
  {
    loss = loss + std::pow(gamma, static_cast<double>(flows.size() - 1 - i)) * MeanInteriorError(flows[i], trueFlow, margin);
  }
  return loss;
}

FineUpdateTrainingProgress
TrainFineUpdate(FineUpdateBlock & block, const FineUpdatePool & training, const FineUpdatePool & validation,
                const FineUpdateTrainingOptions & options,
                const std::function<void(const FineUpdateTrainingProgress &)> & onStep)
{
  if (!training.fixed.defined() || training.fixed.size(0) == 0)
  {
    throw std::invalid_argument("the fine update needs training registrations");
  }
  const int64_t height = training.fixed.size(2);
  const int64_t width = training.fixed.size(3);
  if (options.cropSize > height || options.cropSize > width || options.cropSize <= 2 * Margin)
  {
    throw std::invalid_argument("the fine update's crops must be larger than " + std::to_string(2 * Margin) +
                                " pixels and fit the pool's pairs");
  }
  std::mt19937_64 random(options.seed);
  torch::optim::Adam optimizer(block->parameters(), torch::optim::AdamOptions(options.learningRate));
  block->train();
  const auto mirror = torch::tensor({ -1.0F, 1.0F }).view({ 1, 2, 1, 1 });
  FineUpdateTrainingProgress progress;
  for (int64_t step = 0; step < options.steps; ++step)
  {
    const double rate =
      options.learningRate * 0.5 * (1.0 + std::cos(M_PI * static_cast<double>(step) / static_cast<double>(options.steps)));
    for (auto & group : optimizer.param_groups())
    {
      static_cast<torch::optim::AdamOptions &>(group.options()).lr(rate);
    }
    std::vector<torch::Tensor> fixed, moving, flow, trueFlow;
    for (int i = 0; i < options.batchSize; ++i)
    {
      const auto index = UniformIndex(random, training.fixed.size(0));
      const auto top = UniformIndex(random, height - options.cropSize + 1);
      const auto left = UniformIndex(random, width - options.cropSize + 1);
      const bool flip = UniformIndex(random, 2) == 1;
      const auto crop = [&](const torch::Tensor & images, bool isFlow) {
        auto part = images.slice(0, index, index + 1).slice(2, top, top + options.cropSize).slice(3, left, left + options.cropSize);
        return flip ? (isFlow ? part.flip(3) * mirror : part.flip(3)) : part;
      };
      fixed.push_back(crop(training.fixed, false));
      moving.push_back(crop(training.moving, false));
      flow.push_back(crop(training.flow, true));
      trueFlow.push_back(crop(training.trueFlow, true));
    }
    const auto flows = block->forward(torch::cat(fixed), torch::cat(moving), torch::cat(flow), options.iterations);
    const auto loss = FineUpdateSequenceLoss(flows, torch::cat(trueFlow), options.gamma, Margin);
    optimizer.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(block->parameters(), 1.0);
    optimizer.step();
    progress.step = step + 1;
    progress.loss = loss.item<double>();
    if (progress.step == options.steps && validation.fixed.defined() && validation.fixed.size(0) > 0)
    {
      progress.validationError = FineUpdateError(block, validation, options.iterations);
    }
    if (onStep)
    {
      onStep(progress);
    }
  }
  block->eval();
  return progress;
}

double
FineUpdateError(FineUpdateBlock & block, const FineUpdatePool & pool, int iterations)
{
  torch::NoGradGuard noGradient;
  const bool training = block->is_training();
  block->eval();
  double sum = 0.0;
  for (int64_t i = 0; i < pool.fixed.size(0); ++i)
  {
    auto flow = pool.flow.slice(0, i, i + 1);
    if (iterations > 0)
    {
      flow = block->forward(pool.fixed.slice(0, i, i + 1), pool.moving.slice(0, i, i + 1), flow, iterations).back();
    }
    sum += MeanInteriorError(flow, pool.trueFlow.slice(0, i, i + 1), Margin).item<double>();
  }
  block->train(training);
  return sum / static_cast<double>(pool.fixed.size(0));
}

} // namespace uraft
