#ifndef uraftUnsupervisedLoss_h
#define uraftUnsupervisedLoss_h

#include <torch/torch.h>

#include <functional>
#include <vector>

namespace uraft
{

/** Largest number of MS-SSIM scales (at most Wang's five) for which the coarsest scale still holds the 11x11
 *  window when each scale halves the size, rounding up. Five scales need 161 px or more; 128 px crops get four,
 *  64 px crops three. */
int MaximumSSIMScales(int64_t height, int64_t width);

/** Multi-scale SSIM (Wang, Simoncelli & Bovik 2003): 11x11 Gaussian window (sigma 1.5), K1 = 0.01, K2 = 0.03,
 *  weights 0.0448 0.2856 0.3001 0.2363 0.1333 renormalised when fewer than five scales are used.
 *  Images (N, 1, H, W) with values in [0, dataRange]; returns (N). scales = 0 uses MaximumSSIMScales. */
torch::Tensor MultiScaleSSIM(const torch::Tensor & x, const torch::Tensor & y, int scales = 0, double dataRange = 1.0);

/** First-order smoothness: mean absolute difference of neighbouring flow vectors. With edgeAwareness > 0 each
 *  difference is weighted by exp(-edgeAwareness |dI|) of the fixed image, so motion may change at edges. */
torch::Tensor Smoothness(const torch::Tensor & flow, const torch::Tensor & image = {}, double edgeAwareness = 0.0);

/** RAFT's weighting over the GRU iterations: sum_i gamma^(N-1-i) term(i) / sum_i gamma^(N-1-i), i = 0..N-1,
 *  so that the last iteration counts most. */
torch::Tensor IterationWeightedMean(int iterations, double gamma, const std::function<torch::Tensor(int)> & term);

struct UnsupervisedLossOptions
{
  double gamma = 0.8;             ///< weight gamma^(N-1-i) of GRU iteration i, as RAFT
  double smoothnessWeight = 0.05; ///< of the smoothness term relative to 1 - MS-SSIM
  double edgeAwareness = 0.0;     ///< 0 disables edge-aware smoothness
  int scales = 0;                 ///< MS-SSIM scales; 0 = as many as the crop allows
  bool cyclic = true;             ///< add the moving-image cycle of the U-RAFT loss
  /** Of CensusLoss (UFlow's, robust to speckle and gain) beside MS-SSIM, on the pixels the flow keeps in the frame;
   *  0 disables it. */
  double censusWeight = 0.0;
};

struct LossValue
{
  torch::Tensor total;     ///< scalar to minimise
  double similarity = 0.0; ///< final-iteration 1 - MS-SSIM
  double smoothness = 0.0; ///< final-iteration smoothness
  double featureMatching = 0.0; ///< the trainer's warp-pair terms (see TrainingOptions), 0 when unused:
  double warpFlowError = 0.0;   ///< FeatureMatchingLoss and the L1 flow error in pixels
};

/** Loss of one direction over the GRU iterations: sum_i w_i [1 - MSSSIM(fixed, STN(u_i, moving))
 *  + lambda S(u_i) + kappa Census(fixed, STN(u_i, moving))] / sum_i w_i. Images are normalised (about [-1, 1]); they are mapped to [0, 1] for MS-SSIM. */
LossValue DirectionalLoss(const std::vector<torch::Tensor> & flows,
                          const torch::Tensor & fixed,
                          const torch::Tensor & moving,
                          const UnsupervisedLossOptions & options);

} // namespace uraft

#endif
