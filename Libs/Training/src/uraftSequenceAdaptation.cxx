#include "uraftSequenceAdaptation.h"

#include "uraftFlowEstimator.h"
#include "uraftTrainingData.h"
#include "uraftURAFTSettings.h"

#include <algorithm>
#include <stdexcept>

namespace uraft
{
namespace
{

/** The side of the square pairs drawn from the sequence: its frames' smaller side, at most `largest`, in whole
 *  cells of the network's 1/8 grid. */
int64_t PairSize(const ImageSequence & sequence, int64_t largest)
{
  if (sequence.frames.empty())
  {
    throw std::invalid_argument("adaptation needs a sequence with frames");
  }
  const auto size = sequence.frames.front()->GetLargestPossibleRegion().GetSize();
  const int64_t side = std::min<int64_t>(largest, static_cast<int64_t>(std::min(size[0], size[1])) / 8 * 8);
  if (side < 64)
  {
    throw std::invalid_argument("adaptation needs frames of at least 64 pixels a side");
  }
  return side;
}

/** The known-motion pairs both parts adapt on: the sequence's whole imaged area at up to 256 pixels, as
 *  URAFTTrainFineUpdate's recorded pairs and as the pipeline registers it. */
KnownMotionPairOptions KnownMotionPairsOf(const ImageSequence & sequence)
{
  KnownMotionPairOptions known;
  known.size = PairSize(sequence, 256);
  return known;
}

} // namespace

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
  if (!(options.knownMotionShare >= 0.0 && options.knownMotionShare <= 1.0))
  {
    throw std::invalid_argument("the share of known-motion batches must lie in [0, 1]");
  }
  std::vector<std::pair<SampleSource, double>> sources;
  if (options.knownMotionShare < 1.0)
  {
    SequencePairOptions pairs;
    pairs.size = PairSize(sequence, 128);
    pairs.batchSize = options.batchSize;
    pairs.maximumDownsampling = 1.0;
    sources.emplace_back(MakeSequencePairSource({ sequence }, pairs), 1.0 - options.knownMotionShare);
  }
  if (options.knownMotionShare > 0.0)
  {
    sources.emplace_back(MakeKnownMotionPairSource({ sequence }, KnownMotionPairsOf(sequence)),
                         options.knownMotionShare);
  }

  TrainingOptions training;
  training.steps = options.steps;
  training.knownFlowWeight = 1.0;
  training.iterations = std::max(1, model.metadata.iterations); // the iterations it registers with
  training.learningRate = options.learningRate;
  training.seed = options.seed;
  training.validationInterval = 0;
  training.checkpointInterval = 0;
  torch::manual_seed(options.seed);
  Model adapted = CloneModel(model);
  adapted.network->train();
  Trainer trainer(adapted, training, MixSources(std::move(sources)), {});
  trainer.Run(onStep);
  adapted = trainer.GetModel();
  adapted.network->eval();
  adapted.metadata.trainingSteps = model.metadata.trainingSteps + options.steps; // the trainer counts its own run
  adapted.metadata.trainingData += "; adapted for " + std::to_string(options.steps) + " steps to a sequence of " +
                                   std::to_string(sequence.frames.size()) + " frames";
  return adapted;
}

Model AdaptFineUpdateToSequence(const Model & model, const ImageSequence & sequence, const AdaptationOptions & options,
                                const std::function<void(const FineUpdateTrainingProgress &)> & onStep)
{
  if (!model.fineUpdate)
  {
    throw std::invalid_argument("the model has no fine update to adapt");
  }
  if (options.fineUpdateSteps < 1)
  {
    throw std::invalid_argument("the fine update's adaptation needs at least one step");
  }
  const KnownMotionPairOptions known = KnownMotionPairsOf(sequence);
  const SampleSource pairs = MakeKnownMotionPairSource({ sequence }, known);

  torch::manual_seed(options.seed);
  std::mt19937_64 random(options.seed);
  Model adapted = CloneModel(model);
  FlowEstimator network(adapted); // shares the copy's modules; RegisterForFineUpdate turns its fine update off
  URAFTSettings{}.ApplyTo(network, /*warmStarted=*/false, /*refined=*/false, known.size); // as the pipeline's
  std::vector<FineUpdatePool> registered;
  for (int i = 0; i < options.fineUpdatePairs; ++i)
  {
    registered.push_back(RegisterForFineUpdate(network, pairs(random)));
  }
  FineUpdateTrainingOptions training;
  training.steps = options.fineUpdateSteps;
  training.cropSize = std::min<int64_t>(128, known.size);
  training.iterations = std::max(1, model.metadata.fineUpdateIterations);
  training.learningRate = options.fineUpdateLearningRate;
  training.seed = options.seed;
  TrainFineUpdate(adapted.fineUpdate, ConcatenateFineUpdatePools(registered), {}, training, onStep);
  adapted.metadata.trainingData += "; fine update adapted for " + std::to_string(options.fineUpdateSteps) +
                                   " steps to " + std::to_string(options.fineUpdatePairs) +
                                   " known-motion pairs of the sequence";
  return adapted;
}

} // namespace uraft
