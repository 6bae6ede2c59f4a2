#ifndef uraftFineUpdateTraining_h
#define uraftFineUpdateTraining_h

#include "uraftFineUpdateBlock.h"
#include "uraftTrainingSample.h"

#include <functional>

namespace uraft
{

class FlowEstimator;

/** Registrations of the network with a known answer, as a fine update learns from them. */
struct FineUpdatePool
{
  torch::Tensor fixed;    ///< (N, 1, H, W) normalised as the network's inputs
  torch::Tensor moving;   ///< (N, 1, H, W)
  torch::Tensor flow;     ///< (N, 2, H, W) the network's field, pixels
  torch::Tensor trueFlow; ///< (N, 2, H, W)
};

/** Each pair of a labelled batch registered by `estimator`, whose fine update, if any, this turns off (0 iterations). */
FineUpdatePool RegisterForFineUpdate(FlowEstimator & estimator, const TrainingSample & labelled);

/** Concatenates pools of one image size along the batch axis. */
FineUpdatePool ConcatenateFineUpdatePools(const std::vector<FineUpdatePool> & pools);

struct FineUpdateTrainingOptions
{
  int64_t steps = 8000;
  int batchSize = 8;
  int64_t cropSize = 128;     ///< random crops of the pool's pairs, flipped left-right at random
  int iterations = 4;         ///< of the fine update, each supervised
  double learningRate = 5e-4; ///< Adam, cosine decay to zero
  double gamma = 0.8;         ///< weight of earlier iterations, as RAFT's sequence loss
  uint64_t seed = 1;
};

struct FineUpdateTrainingProgress
{
  int64_t step = 0;
  double loss = 0.0;           ///< the step's sequence loss, pixels
  double validationError = -1.0; ///< mean end-point error on the validation pool at the last step; negative before
};

/** RAFT's sequence loss of a fine update's flows against the truth: gamma-weighted mean end-point errors, the
 *  outer `margin` pixels left out (where the truth leaves the image). */
torch::Tensor FineUpdateSequenceLoss(const std::vector<torch::Tensor> & flows, const torch::Tensor & trueFlow,
                                     double gamma, int64_t margin);

/** Trains `block` on random crops of `training`; the network's fields stay as registered. */
FineUpdateTrainingProgress TrainFineUpdate(FineUpdateBlock & block, const FineUpdatePool & training,
                                           const FineUpdatePool & validation, const FineUpdateTrainingOptions & options,
                                           const std::function<void(const FineUpdateTrainingProgress &)> & onStep = {});

/** Mean end-point error (pixels) of the pool's fields after `iterations` of `block` (0: as registered), without
 *  the outer 8 pixels. */
double FineUpdateError(FineUpdateBlock & block, const FineUpdatePool & pool, int iterations);

} // namespace uraft

#endif
