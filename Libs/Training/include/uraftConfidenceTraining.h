#ifndef uraftConfidenceTraining_h
#define uraftConfidenceTraining_h

#include "uraftConfidenceNetwork.h"
#include "uraftTrainingSample.h"

#include <functional>
#include <random>

namespace uraft
{

/** The negative log-likelihood of end-point errors e under exponential laws of means b, log b + e / b, averaged
 *  over the pixels where mask is 1. Its minimum over b is at b = e: the expected error. b, e, mask (N, 1, H, W). */
torch::Tensor ExpectedErrorLoss(const torch::Tensor & expectedError, const torch::Tensor & error,
                                const torch::Tensor & mask);

/** Registrations with a known answer, as the confidence network learns from them. */
struct ConfidencePool
{
  torch::Tensor evidence; ///< (N, ConfidenceEvidenceChannels, H, W), ConfidenceEvidence of each registration
  torch::Tensor error;    ///< (N, 1, H, W) true end-point error of the forward flow, pixels
  torch::Tensor mask;     ///< (N, 1, H, W) 1 where the truth is known (it stays in the image)
};

/** Concatenates pools of one image size along the batch axis. */
ConfidencePool ConcatenatePools(const std::vector<ConfidencePool> & pools);

/** Labelled pairs from unlabelled images, as the warp pairs of training: the moving image is the image itself, the
 *  fixed one its warp by a random smooth flow (RandomSmoothFlow, largest component log-uniform in
 *  [minimumAmplitude, maximumAmplitude] pixels), each with its own multiplicative noise and the moving one with a
 *  gain change, so that the flow is the exact answer. */
struct WarpedPairOptions
{
  double minimumAmplitude = 0.3;
  double maximumAmplitude = 8.0;
  double speckle = 0.2;    ///< standard deviation of the multiplicative noise
  double gainRange = 0.2;  ///< moving image's gain in [1 - r, 1 + r]
};
TrainingSample WarpedPairs(const torch::Tensor & images, const WarpedPairOptions & options, std::mt19937_64 & random);

struct ConfidenceTrainingOptions
{
  int64_t steps = 2000;
  int batchSize = 8;
  double learningRate = 1e-3; ///< Adam, decayed linearly to a tenth
  uint64_t seed = 1;
};

struct ConfidenceTrainingProgress
{
  int64_t step = 0;
  double loss = 0.0;           ///< ExpectedErrorLoss of the step's batch
  double validationLoss = -1.0; ///< on the validation pool at the last step; negative before
};

/** Trains `network` on random batches of `training` and returns the last progress. */
ConfidenceTrainingProgress TrainConfidenceNetwork(ConfidenceNetwork & network, const ConfidencePool & training,
                                                  const ConfidencePool & validation,
                                                  const ConfidenceTrainingOptions & options,
                                                  const std::function<void(const ConfidenceTrainingProgress &)> & onStep = {});

/** ExpectedErrorLoss of `network` over a pool, in batches, without gradients. */
double ConfidenceLoss(ConfidenceNetwork & network, const ConfidencePool & pool);

} // namespace uraft

#endif
