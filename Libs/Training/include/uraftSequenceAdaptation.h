#ifndef uraftSequenceAdaptation_h
#define uraftSequenceAdaptation_h

#include "uraftFineUpdateTraining.h"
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
  int batchSize = 2; ///< pairs of 128-pixel crops in a batch of frame pairs (a known-motion batch is one pair)
  double learningRate = 1e-4; ///< peak of the one-cycle schedule: a quarter of training's, for a trained model
  /** Share of the network's batches that are known-motion pairs of the sequence's frames (as the fine update's),
   *  learned from their known field as well as without it; the rest are pairs of its frames, unsupervised. */
  double knownMotionShare = 0.75;
  int fineUpdateSteps = 0;              ///< AdaptFineUpdateToSequence's steps
  int fineUpdatePairs = 96;             ///< known-motion pairs of the sequence's frames the fine update learns from
  double fineUpdateLearningRate = 1e-4; ///< start of the cosine decay: a fifth of the fine update's training
};

/** A copy of `model` fine-tuned for options.steps with the unsupervised loss of TrainingOptions, at the model's own
 *  iterations: on pairs of the sequence's frames (random gaps and crops, as URAFTTrain's recorded pairs) and, for
 *  options.knownMotionShare of the batches, on its frames warped by known fields (MakeKnownMotionPairSource), whose
 *  field is learned as well (TrainingOptions::knownFlowWeight); `model` itself is left as it is. The same seed and
 *  thread count give the same copy. `onStep` runs after every step. Throws std::invalid_argument for a sequence
 *  without two frames of at least 64 pixels a side, or a share outside [0, 1]. */
Model AdaptToSequence(const Model & model, const ImageSequence & sequence, const AdaptationOptions & options,
                      const std::function<void(const TrainingProgress &)> & onStep = {});

/** A copy of `model` whose fine update is trained further for options.fineUpdateSteps on the sequence's own frames
 *  warped by known fields (MakeKnownMotionPairSource), registered by the copy's network as the pipeline registers
 *  them before its fine update: the network learns nothing here, and the fine update learns what the network's
 *  field misses on this scanner's images. Run it after AdaptToSequence, on its result, if both. The same seed and
 *  thread count give the same copy. Throws std::invalid_argument for a model without a fine update, no step, or a
 *  sequence without a frame of at least 64 pixels a side. */
Model AdaptFineUpdateToSequence(const Model & model, const ImageSequence & sequence, const AdaptationOptions & options,
                                const std::function<void(const FineUpdateTrainingProgress &)> & onStep = {});

} // namespace uraft

#endif
