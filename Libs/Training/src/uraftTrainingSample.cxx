#include "uraftTrainingSample.h"

namespace uraft
{

double
Uniform(std::mt19937_64 & random, double low, double high)
{
  return low + (high - low) * (static_cast<double>(random() >> 11) * 0x1.0p-53);
}

int64_t
UniformIndex(std::mt19937_64 & random, int64_t count)
{
  return static_cast<int64_t>(random() % static_cast<std::uint64_t>(count));
}

namespace
{

torch::Tensor
Photometric(const torch::Tensor & image, std::mt19937_64 & random, const AugmentationOptions & options)
{
  const auto n = image.size(0);
  std::vector<torch::Tensor> out;
  for (int64_t i = 0; i < n; ++i)
  {
    auto x = image[i];
    const double low = x.min().item<double>();
    const double high = x.max().item<double>();
    const double range = std::max(high - low, 1e-6);
    auto unit = (x - low) / range;
    unit = unit.pow(Uniform(random, 1.0 - options.gammaRange, 1.0 + options.gammaRange));
    const auto noiseSeed = static_cast<int64_t>(random() >> 1);
    if (options.speckleStandardDeviation > 0.0)
    {
      auto generator = at::detail::createCPUGenerator(noiseSeed);
      auto noise = at::normal(0.0, options.speckleStandardDeviation, unit.sizes(), generator);
      unit = (unit * (1.0 + noise)).clamp_min(0.0);
    }
    out.push_back(unit * range * Uniform(random, 1.0 - options.gainRange, 1.0 + options.gainRange) + low);
  }
  return torch::stack(out);
}

} // namespace

TrainingSample
Augment(const TrainingSample & sample, std::mt19937_64 & random, const AugmentationOptions & options)
{
  TrainingSample out = sample;
  if (Uniform(random, 0, 1) < options.flipProbability)
  {
    out.fixed = out.fixed.flip({ 3 });
    out.moving = out.moving.flip({ 3 });
    if (out.trueFlow.defined())
    {
      out.trueFlow = out.trueFlow.flip({ 3 }) * torch::tensor({ -1.0f, 1.0f }).view({ 1, 2, 1, 1 });
    }
  }
  if (!out.trueFlow.defined() && Uniform(random, 0, 1) < options.swapProbability)
  {
    std::swap(out.fixed, out.moving);
  }
  out.fixed = Photometric(out.fixed, random, options);
  out.moving = Photometric(out.moving, random, options);
  return out;
}

TrainingSample
ConcatenateSamples(const std::vector<TrainingSample> & samples)
{
  TORCH_CHECK(!samples.empty(), "no samples to concatenate");
  std::vector<torch::Tensor> fixed, moving, flows;
  bool labelled = true;
  for (const auto & s : samples)
  {
    fixed.push_back(s.fixed);
    moving.push_back(s.moving);
    labelled = labelled && s.trueFlow.defined();
    if (s.trueFlow.defined())
    {
      flows.push_back(s.trueFlow);
    }
  }
  TrainingSample out{ torch::cat(fixed), torch::cat(moving), {} };
  if (labelled)
  {
    out.trueFlow = torch::cat(flows);
  }
  return out;
}

} // namespace uraft
