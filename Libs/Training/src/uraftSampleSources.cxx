#include "uraftSampleSources.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace uraft
{

namespace F = torch::nn::functional;

SampleSource
MakeSequencePairSource(std::vector<torch::Tensor> frameStacks, const SequencePairOptions & options)
{
  // One (T, H, W) tensor per sequence, in its stored type (8-bit recordings take a quarter of float's memory).
  auto frames = std::make_shared<std::vector<torch::Tensor>>();
  for (auto & stack : frameStacks)
  {
    TORCH_CHECK(stack.dim() == 3, "a sequence's frames must be a (T, H, W) tensor");
    if (stack.size(0) >= 2 && std::min(stack.size(1), stack.size(2)) >= options.size)
    {
      frames->push_back(stack);
    }
  }
  if (frames->empty())
  {
    throw std::invalid_argument("no training sequence has two frames of at least " + std::to_string(options.size) +
                                " pixels");
  }

  return [frames, options](std::mt19937_64 & random) {
    std::vector<torch::Tensor> fixed, moving;
    while (static_cast<int>(fixed.size()) < options.batchSize)
    {
      const auto & sequence = (*frames)[UniformIndex(random, static_cast<int64_t>(frames->size()))];
      const int64_t count = sequence.size(0);
      const int64_t gap = 1 + UniformIndex(random, std::min<int64_t>(options.maximumFrameGap, count - 1));
      const int64_t first = UniformIndex(random, count - gap);
      const int64_t height = sequence.size(1);
      const int64_t width = sequence.size(2);
      const double largest = std::min<double>(options.maximumDownsampling,
                                              static_cast<double>(std::min(height, width)) / options.size);
      const auto extent = static_cast<int64_t>(options.size * Uniform(random, 1.0, std::max(1.0, largest)));
      int64_t top = UniformIndex(random, height - extent + 1);
      int64_t left = UniformIndex(random, width - extent + 1);
      auto crop = [&](int64_t index, int64_t cropTop, int64_t cropLeft) {
        auto region =
          sequence[index].slice(0, cropTop, cropTop + extent).slice(1, cropLeft, cropLeft + extent).to(torch::kFloat);
        return F::interpolate(region.unsqueeze(0).unsqueeze(0),
                              F::InterpolateFuncOptions()
                                .size(std::vector<int64_t>{ options.size, options.size })
                                .mode(torch::kBilinear)
                                .align_corners(false));
      };
      // Crops mostly outside the imaged area (black borders, water) teach little: take the richest of a few.
      torch::Tensor best;
      double bestContent = -1.0;
      for (int attempt = 0; attempt < 8 && bestContent < options.minimumContent; ++attempt)
      {
        const int64_t tryTop = attempt == 0 ? top : UniformIndex(random, height - extent + 1);
        const int64_t tryLeft = attempt == 0 ? left : UniformIndex(random, width - extent + 1);
        auto candidate = crop(first, tryTop, tryLeft);
        const double content = (candidate > candidate.min() + 2.0).to(torch::kFloat).mean().item<double>();
        if (content > bestContent)
        {
          bestContent = content;
          best = candidate;
          top = tryTop;
          left = tryLeft;
        }
      }
      fixed.push_back(best);
      moving.push_back(crop(first + gap, top, left));
    }
    return TrainingSample{ torch::cat(fixed), torch::cat(moving), {} };
  };
}

SampleSource
MakePoolSource(TrainingSample pool, int batchSize)
{
  TORCH_CHECK(pool.fixed.defined() && pool.fixed.size(0) > 0, "an empty pool of pairs");
  auto shared = std::make_shared<TrainingSample>(std::move(pool));
  return [shared, batchSize](std::mt19937_64 & random) {
    std::vector<int64_t> picks;
    for (int i = 0; i < batchSize; ++i)
    {
      picks.push_back(UniformIndex(random, shared->fixed.size(0)));
    }
    const auto index = torch::tensor(picks, torch::kLong);
    TrainingSample batch{ shared->fixed.index_select(0, index).to(torch::kFloat),
                          shared->moving.index_select(0, index).to(torch::kFloat), {} };
    if (shared->trueFlow.defined())
    {
      batch.trueFlow = shared->trueFlow.index_select(0, index).to(torch::kFloat);
    }
    return batch;
  };
}

SampleSource
MixSources(std::vector<std::pair<SampleSource, double>> weightedSources)
{
  double total = 0.0;
  for (const auto & source : weightedSources)
  {
    total += source.second;
  }
  if (weightedSources.empty() || total <= 0.0)
  {
    throw std::invalid_argument("no training source with a positive weight");
  }
  return [weightedSources, total](std::mt19937_64 & random) {
    double pick = Uniform(random, 0.0, total);
    for (const auto & source : weightedSources)
    {
      if (pick < source.second)
      {
        return source.first(random);
      }
      pick -= source.second;
    }
    return weightedSources.back().first(random);
  };
}

} // namespace uraft
