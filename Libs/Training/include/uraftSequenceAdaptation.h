#ifndef uraftSequenceAdaptation_h
#define uraftSequenceAdaptation_h

#include "uraftImageTypes.h"
#include "uraftModelFile.h"
#include "uraftTrainer.h"

#include <cstdint>
#include <functional>

namespace uraft
{

/** Test-time adaptation of a model to the sequence it is about to register. */
struct AdaptationOptions
{
  int steps = 0;
  std::uint64_t seed = 1;
  int batchSize = 2;
  double learningRate = 1e-4; ///< peak of the one-cycle schedule: a quarter of training's, for a trained model
};

/** A copy of `model` fine-tuned for options.steps on pairs of the sequence's own frames (random gaps and crops, as
 *  URAFTTrain's recorded pairs) with the unsupervised loss of TrainingOptions; `model` itself is left as it is. The
 *  same seed and thread count give the same copy. `onStep` runs after every step. Throws std::invalid_argument
 *  for a sequence without two frames of at least 64 pixels a side. */
Model AdaptToSequence(const Model & model, const ImageSequence & sequence, const AdaptationOptions & options,
                      const std::function<void(const TrainingProgress &)> & onStep = {});

} // namespace uraft

#endif
