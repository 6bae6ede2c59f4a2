#ifndef uraftSpatialTransformer_h
#define uraftSpatialTransformer_h

#include <torch/torch.h>

namespace uraft
{

/** Differentiable bilinear warp with the ITK convention: out(x) = moving(x + u(x)), so that
 *  fixed ~ WarpImage(moving, u) for the flow u of the pair (fixed, moving).
 *  images (N, C, H, W); flow (N, 2, H, W) in pixels, x then y. Outside the image the border value is used. */
torch::Tensor WarpImage(const torch::Tensor & images, const torch::Tensor & flow);

/** Pixels (N, 1, H, W) whose flow (N, 2, H, W, pixels) lands inside the image, where WarpImage samples the image
 *  rather than its border: elsewhere the warped value is made up. Not differentiated. */
torch::Tensor InsideFrameMask(const torch::Tensor & flow);

} // namespace uraft

#endif
