#include "uraftConfidenceTraining.h"

#include "uraftSpatialTransformer.h"
#include "uraftTrainer.h"

#include <cmath>
#include <stdexcept>

namespace uraft
{

torch::Tensor
ExpectedErrorLoss(const torch::Tensor & expectedError, const torch::Tensor & error, const torch::Tensor & mask)
{
  const auto likelihood = torch::log(expectedError) + error / expectedError;
  return (likelihood * mask).sum() / mask.sum().clamp_min(1.0);
}

ConfidencePool
ConcatenatePools(const std::vector<ConfidencePool> & pools)
{
  if (pools.empty())
  {
    throw std::invalid_argument("no confidence pools to concatenate");
  }
  std::vector<torch::Tensor> evidence, error, mask;
  for (const auto & pool : pools)
  {
    evidence.push_back(pool.evidence);
    error.push_back(pool.error);
    mask.push_back(pool.mask);
  }
  return { torch::cat(evidence), torch::cat(error), torch::cat(mask) };
}

TrainingSample
WarpedPairs(const torch::Tensor & images, const WarpedPairOptions & options, std::mt19937_64 & random)
{
  const int64_t batch = images.size(0);
  std::vector<torch::Tensor> flows;
  for (int64_t i = 0; i < batch; ++i)
  {
    const double amplitude = options.minimumAmplitude *
      std::pow(options.maximumAmplitude / options.minimumAmplitude, Uniform(random, 0.0, 1.0));
    flows.push_back(RandomSmoothFlow(1, images.size(2), images.size(3), amplitude, random));
  }
  const auto flow = torch::cat(flows);
  const auto image = images.to(torch::kFloat);
  // The generator seeds LibTorch's noise, so that a pool is reproducible.
  auto generator = at::detail::createCPUGenerator(random());
  const auto noise = [&](const torch::Tensor & like) {
    return (1.0 + options.speckle * at::randn(like.sizes(), generator, like.options())).clamp_min(0.0);
  };
  const double gain = Uniform(random, 1.0 - options.gainRange, 1.0 + options.gainRange);
  TrainingSample sample;
  sample.fixed = WarpImage(image, flow) * noise(image);
  sample.moving = image * noise(image) * gain;
  sample.trueFlow = flow;
  return sample;
}

double
ConfidenceLoss(ConfidenceNetwork & network, const ConfidencePool & pool)
{
  torch::NoGradGuard noGradient;
  const bool training = network->is_training();
  network->eval();
  double weighted = 0.0, pixels = 0.0;
  for (int64_t start = 0; start < pool.evidence.size(0); start += 8)
  {
    const int64_t end = std::min(start + 8, pool.evidence.size(0));
    const auto mask = pool.mask.slice(0, start, end);
    const double count = mask.sum().item<double>();
    weighted += count *
      ExpectedErrorLoss(network->forward(pool.evidence.slice(0, start, end)), pool.error.slice(0, start, end), mask)
        .item<double>();
    pixels += count;
  }
  network->train(training);
  return pixels > 0.0 ? weighted / pixels : 0.0;
}

ConfidenceTrainingProgress
TrainConfidenceNetwork(ConfidenceNetwork & network, const ConfidencePool & training, const ConfidencePool & validation,
                       const ConfidenceTrainingOptions & options,
                       const std::function<void(const ConfidenceTrainingProgress &)> & onStep)
{
  if (!training.evidence.defined() || training.evidence.size(0) == 0)
  {
    throw std::invalid_argument("the confidence network needs training registrations");
  }
  std::mt19937_64 random(options.seed);
  torch::optim::Adam optimizer(network->parameters(), torch::optim::AdamOptions(options.learningRate));
  network->train();
  ConfidenceTrainingProgress progress;
  for (int64_t step = 0; step < options.steps; ++step)
  {
    const double rate = options.learningRate * (1.0 - 0.9 * static_cast<double>(step) / static_cast<double>(options.steps));
    for (auto & group : optimizer.param_groups())
    {
      static_cast<torch::optim::AdamOptions &>(group.options()).lr(rate);
    }
    std::vector<int64_t> indices;
    for (int i = 0; i < options.batchSize; ++i)
    {
      indices.push_back(UniformIndex(random, training.evidence.size(0)));
    }
    const auto chosen = torch::tensor(indices, torch::kLong);
    const auto loss = ExpectedErrorLoss(network->forward(training.evidence.index_select(0, chosen)),
                                        training.error.index_select(0, chosen), training.mask.index_select(0, chosen));
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    progress.step = step + 1;
    progress.loss = loss.item<double>();
    if (progress.step == options.steps && validation.evidence.defined() && validation.evidence.size(0) > 0)
    {
      progress.validationLoss = ConfidenceLoss(network, validation);
    }
    if (onStep)
    {
      onStep(progress);
    }
  }
  network->eval();
  return progress;
}

} // namespace uraft
