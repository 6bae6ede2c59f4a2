#ifndef uraftCensusLoss_h
#define uraftCensusLoss_h

#include "uraftSpatialTransformer.h" // InsideFrameMask, the out-of-frame mask of its `valid` pixels

#include <torch/torch.h>

namespace uraft
{

/** Side of the census neighbourhood, as UFlow's (Jonschkowski et al. 2020). */
constexpr int CensusPatchSize = 7;

/** Soft census transform of images (N, 1, H, W): for each of the 7 x 7 neighbours its difference d from the centre,
 *  mapped to d / sqrt(0.81 s^2 + d^2), s the neighbourhood's RMS difference (floored at 1e-3 of the image's range).
 *  Gain and offset leave it unchanged, so a speckle pattern under another gain or time-gain compensation keeps its
 *  signature. Returns (N, 49, H, W); borders replicate the edge. */
torch::Tensor CensusTransform(const torch::Tensor & images);

/** UFlow's census loss between a fixed image and the moving image warped onto it: per pixel the soft Hamming
 *  distance of the census transforms, mean over neighbours of q^2 / (0.1 + q^2), under the robust penalty
 *  (x + 0.01)^0.4 - 0.01^0.4, averaged over `valid` pixels (all when undefined) away from the 3-pixel border.
 *  Zero for identical images; a gain or offset change of either image leaves it unchanged. */
torch::Tensor CensusLoss(const torch::Tensor & fixed, const torch::Tensor & warped, const torch::Tensor & valid = {});

} // namespace uraft

#endif
