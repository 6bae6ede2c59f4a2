#ifndef uraftFeatureMatchingLoss_h
#define uraftFeatureMatchingLoss_h

#include <torch/torch.h>

namespace uraft
{

/** Contrastive matching loss on RAFT's correlation features, for image pairs whose correspondence is known because
 *  one image was made from the other (a random warp of an unlabelled frame; no annotation involved).
 *
 *  Each fixed-image cell's correlation with every moving-image cell (the all-pairs volume, dot products over
 *  sqrt(D)) is turned into a distribution by a softmax; the loss is its cross-entropy with the true match,
 *  position + flow / 8, spread bilinearly over the four nearest cells. Cells whose match falls outside the moving
 *  image do not count. fixedFeatures and movingFeatures are (N, D, h, w); flow is (N, 2, 8h, 8w) in pixels with
 *  fixed(x) ~ moving(x + flow(x)). Returns the mean over counted cells (0 when none counts). */
torch::Tensor FeatureMatchingLoss(const torch::Tensor & fixedFeatures,
                                  const torch::Tensor & movingFeatures,
                                  const torch::Tensor & flow);

} // namespace uraft

#endif
