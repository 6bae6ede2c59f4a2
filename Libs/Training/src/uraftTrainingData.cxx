#include "uraftTrainingData.h"

#include "uraftTensorImageBridge.h"
#include "uraftUltrasoundSimulator.h"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace uraft
{
namespace
{

namespace F = torch::nn::functional;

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

} // namespace

TrainingSample
SimulatePair(const SimulatedPairOptions & options, std::uint64_t seed)
{
  std::mt19937_64 random(seed);
  UltrasoundSimulatorParameters parameters;
  parameters.width = static_cast<unsigned>(options.size);
  parameters.height = static_cast<unsigned>(options.size);
  parameters.spacing = Uniform(random, options.minimumSpacing, options.maximumSpacing);
  parameters.tissue = Uniform(random, 0, 1) < 0.5 ? Tissue::Lung : Tissue::Liver;
  parameters.seed = random();
  const UltrasoundSimulator simulator(parameters);

  const auto fixed = simulator.Render(nullptr, random());
  const auto simulationGrid = simulator.MakeSimulationGrid();
  const SmoothRandomDeformation deformation(simulationGrid,
                                            Uniform(random, 0.1, 1.0) * options.maximumDisplacement,
                                            Uniform(random, options.minimumCorrelationLength, options.maximumCorrelationLength),
                                            random());
  const auto moving =
    simulator.Render(deformation.Sample(simulationGrid), random(), Uniform(random, 0.0, options.maximumOutOfPlane));
  const auto truth = deformation.Sample(fixed);

  TrainingSample sample;
  sample.fixed = ImageToTensor(fixed).view({ 1, 1, options.size, options.size });
  sample.moving = ImageToTensor(moving).view({ 1, 1, options.size, options.size });
  sample.trueFlow = DisplacementFieldToFlow(truth).unsqueeze(0);
  return sample;
}

SampleSource
MakeSimulatedPairSource(const SimulatedPairOptions & options)
{
  return [options](std::mt19937_64 & random) {
    std::vector<TrainingSample> batch;
    for (int i = 0; i < options.batchSize; ++i)
    {
      batch.push_back(SimulatePair(options, FirstTrainingSeed | (random() >> 24)));
    }
    return ConcatenateSamples(batch);
  };
}

std::vector<TrainingSample>
MakeSimulatedValidationSet(const SimulatedPairOptions & options, int count, std::uint64_t firstSeed)
{
  if (firstSeed + static_cast<std::uint64_t>(count) > FirstTrainingSeed)
  {
    throw std::invalid_argument("validation seeds must lie below the training seeds");
  }
  std::vector<TrainingSample> samples;
  for (int i = 0; i < count; ++i)
  {
    samples.push_back(SimulatePair(options, firstSeed + static_cast<std::uint64_t>(i)));
  }
  return samples;
}

SampleSource
MakeSequencePairSource(const std::vector<ImageSequence> & sequences, const SequencePairOptions & options)
{
  auto frames = std::make_shared<std::vector<torch::Tensor>>(); // one (T, H, W) tensor per sequence
  for (const auto & sequence : sequences)
  {
    if (sequence.frames.size() < 2)
    {
      continue;
    }
    const auto size = sequence.frames.front()->GetLargestPossibleRegion().GetSize();
    if (static_cast<int64_t>(std::min(size[0], size[1])) < options.size)
    {
      continue;
    }
    std::vector<torch::Tensor> stack;
    for (const auto & frame : sequence.frames)
    {
      stack.push_back(ImageToTensor(frame));
    }
    frames->push_back(torch::stack(stack));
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
        auto region = sequence[index].slice(0, cropTop, cropTop + extent).slice(1, cropLeft, cropLeft + extent);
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
