#include "uraftTrainingData.h"

#include "uraftTensorImageBridge.h"
#include "uraftUltrasoundSimulator.h"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace uraft
{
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
  std::vector<torch::Tensor> frameStacks;
  for (const auto & sequence : sequences)
  {
    std::vector<torch::Tensor> stack;
    for (const auto & frame : sequence.frames)
    {
      stack.push_back(ImageToTensor(frame));
    }
    if (!stack.empty())
    {
      frameStacks.push_back(torch::stack(stack));
    }
  }
  return MakeSequencePairSource(std::move(frameStacks), options);
}

} // namespace uraft
