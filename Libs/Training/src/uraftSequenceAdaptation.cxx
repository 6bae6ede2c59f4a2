#include "uraftSequenceAdaptation.h"

#include "uraftTrainingData.h"

#include <algorithm>
#include <stdexcept>

namespace uraft
{

Model AdaptToSequence(const Model & model, const ImageSequence & sequence, const AdaptationOptions & options,
                      const std::function<void(const TrainingProgress &)> & onStep)
{
  if (options.steps < 1)
  {
    throw std::invalid_argument("adaptation needs at least one step");
  }
  if (sequence.frames.size() < 2)
  {
    throw std::invalid_argument("adaptation needs a sequence of at least two frames");
  }
  const auto size = sequence.frames.front()->GetLargestPossibleRegion().GetSize();
  SequencePairOptions pairs;
  pairs.size = std::min<int64_t>(128, static_cast<int64_t>(std::min(size[0], size[1])) / 8 * 8);
  if (pairs.size < 64)
  {
    throw std::invalid_argument("adaptation needs frames of at least 64 pixels a side");
  }
  pairs.batchSize = options.batchSize;
  pairs.maximumDownsampling = 1.0;

  TrainingOptions training;
  training.steps = options.steps;
  training.learningRate = options.learningRate;
  training.seed = options.seed;
  training.validationInterval = 0;
  training.checkpointInterval = 0;
  torch::manual_seed(options.seed);
  Model adapted = CloneModel(model);
  adapted.network->train();
  Trainer trainer(adapted, training, MakeSequencePairSource({ sequence }, pairs), {});
  trainer.Run(onStep);
  adapted = trainer.GetModel();
  adapted.network->eval();
  adapted.metadata.trainingSteps = model.metadata.trainingSteps + options.steps; // the trainer counts its own run
  adapted.metadata.trainingData += "; adapted for " + std::to_string(options.steps) + " steps to a sequence of " +
                                   std::to_string(sequence.frames.size()) + " frames";
  return adapted;
}

} // namespace uraft
