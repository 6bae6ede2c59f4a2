#include "uraftTrainingData.h"

#include "uraftRespiratorySimulation.h"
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

SampleSource
MakeLabelledPairSource(const std::vector<ImageSequence> & sequences, const LabelledPairOptions & options)
{
  const double share = sequences.empty() ? 1.0 : options.simulatedShare;
  std::vector<std::pair<SampleSource, double>> sources;
  if (share > 0.0)
  {
    SimulatedPairOptions simulated;
    simulated.size = options.size;
    simulated.batchSize = 1;
    sources.emplace_back(MakeSimulatedPairSource(simulated), share);
  }
  if (share < 1.0)
  {
    SequencePairOptions recorded;
    recorded.size = options.size;
    recorded.batchSize = 1;
    recorded.maximumDownsampling = 3.2; // down to a 616-pixel side shrunk to 192
    recorded.minimumContent = 0.25;
    auto frames = MakeSequencePairSource(sequences, recorded);
    sources.emplace_back(
      [frames, warped = options.warped](std::mt19937_64 & random) { return WarpedPairs(frames(random).fixed, warped, random); },
      1.0 - share);
  }
  return MixSources(std::move(sources));
}

SampleSource
MakeKnownMotionPairSource(const std::vector<ImageSequence> & sequences, const KnownMotionPairOptions & options)
{
  struct Recording
  {
    std::vector<ImageType::Pointer> frames;
    itk::ImageRegion<2> square;
  };
  auto recordings = std::make_shared<std::vector<Recording>>();
  for (const auto & sequence : sequences)
  {
    if (!sequence.frames.empty())
    {
      const auto square = SquareAround(ImagedArea(sequence.frames));
      if (square.GetSize(0) < static_cast<itk::SizeValueType>(options.size))
      {
        throw std::invalid_argument("a sequence's imaged area (" + std::to_string(square.GetSize(0)) +
                                    " px) is smaller than the known-motion pairs (" + std::to_string(options.size) +
                                    " px)");
      }
      recordings->push_back({ sequence.frames, square });
    }
  }
  if (recordings->empty())
  {
    throw std::invalid_argument("known-motion pairs need recorded frames");
  }
  return [recordings, options](std::mt19937_64 & random) {
    const auto & recording = (*recordings)[UniformIndex(random, static_cast<int64_t>(recordings->size()))];
    const auto & frame = recording.frames[UniformIndex(random, static_cast<int64_t>(recording.frames.size()))];
    const auto shrunk = CropAndDownsample(frame, recording.square, static_cast<unsigned>(options.size));
    const auto pair = MakeKnownMotionPair(shrunk, options.motion, FirstTrainingSeed | (random() >> 24));
    const auto tensor = [&](const ImageType * image) {
      return ImageToTensor(image).to(torch::kFloat).view({ 1, 1, options.size, options.size });
    };
    return TrainingSample{ tensor(pair.fixed), tensor(pair.moving),
                           DisplacementFieldToFlow(pair.truth).to(torch::kFloat).unsqueeze(0) };
  };
}

std::vector<TrainingSample>
SimulateBreathingPairs(const BreathingPairOptions & options, std::uint64_t seed)
{
  RespiratorySimulationParameters parameters;
  parameters.width = static_cast<unsigned>(options.size);
  parameters.height = static_cast<unsigned>(options.size);
  parameters.spacing = options.spacing;
  parameters.tissue = seed % 2 == 0 ? Tissue::Lung : Tissue::Liver;
  parameters.numberOfFrames = std::max(2U, options.frames);
  parameters.frameRate = options.frameRate;
  parameters.outOfPlane = options.outOfPlane;
  parameters.seed = seed;
  const auto simulation = SimulateRespiratoryUltrasound(parameters);
  const auto & frames = simulation.sequence.frames;
  const auto fixed = ImageToTensor(frames.front()).to(torch::kFloat).unsqueeze(0).unsqueeze(0);
  std::vector<TrainingSample> pairs;
  for (size_t i = 1; i < frames.size(); ++i)
  {
    pairs.push_back({ fixed, ImageToTensor(frames[i]).to(torch::kFloat).unsqueeze(0).unsqueeze(0),
                      DisplacementFieldToFlow(simulation.groundTruth.fields[i]).to(torch::kFloat).unsqueeze(0) });
  }
  return pairs;
}

} // namespace uraft
