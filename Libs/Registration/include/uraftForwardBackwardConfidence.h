#ifndef uraftForwardBackwardConfidence_h
#define uraftForwardBackwardConfidence_h

#include "uraftImageTypes.h"

#include <torch/torch.h>

namespace uraft
{

/** How far the forward-backward check tolerates a mismatch: |d|^2 < Alpha (|u_f|^2 + |u_b|^2) + Beta, pixels
 *  squared, as in UnFlow's occlusion test (Meister et al. 2018). */
struct ConfidenceTolerance
{
  static constexpr double Alpha = 0.01;
  static constexpr double Beta = 0.5;
};

/** Per-pixel confidence in [0, 1] of a forward field from its agreement with the backward one: with the forward
 *  flow u_f (fixed(x) ~ moving(x + u_f(x))) and the backward flow u_b of the swapped pair on the same grid, the
 *  mismatch d(x) = u_f(x) + u_b(x + u_f(x)) gives exp(-|d|^2 / (Alpha (|u_f|^2 + |u_b|^2) + Beta)). 1 where the two
 *  registrations agree; 0 where x + u_f(x) leaves the image. Flows (2, H, W) in pixels; returns (H, W). */
torch::Tensor ForwardBackwardConfidence(const torch::Tensor & forward, const torch::Tensor & backward);

/** How much texture the fixed image offers a registration at each pixel, in [0, 1): v / (v + tau^2) for its local
 *  variance v (Gaussian window of 3 pixels) and tau^2 a fiftieth of the image's median local variance, so that the
 *  measure is blind to gain and near 1 wherever there is speckle. Echo-free regions, where the forward and backward
 *  fields agree but neither is right, score low. (The fiftieth was chosen on the benchmark: Docs/Results.md.) */
ImageType::Pointer TextureConfidence(const ImageType * fixed);

/** The confidence of a registration of `fixed`, on its grid: the forward-backward agreement of its flows (pixels)
 *  times the fixed image's TextureConfidence: what ConfidenceEstimator gives without a network. */
ImageType::Pointer FieldConfidence(const ImageType * fixed, const torch::Tensor & forward, const torch::Tensor & backward);

} // namespace uraft

#endif
