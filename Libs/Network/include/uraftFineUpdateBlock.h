#ifndef uraftFineUpdateBlock_h
#define uraftFineUpdateBlock_h

#include <torch/torch.h>

#include <vector>

namespace uraft
{

/** A learned update of a flow at the images' own resolution, after RAFT's 1/8-resolution estimate. Each iteration
 *  warps the moving image by the current flow and predicts a correction from the fixed image, the warped one, their
 *  difference, and block-matching costs: for every 4 x 4 block, the mean squared difference between the fixed image
 *  and the warped one shifted by each whole-pixel offset up to SearchRadius. The costs say directly where each block
 *  fits best, which the images alone let a network find only by chance (Docs/Notebook.md, 2026-12-24). It sees the
 *  blocks' pixels as channels (pixel unshuffle), through dilated convolutions that reach about 66 pixels. It sees
 *  the images as PrepareImages gives them. */
class FineUpdateBlockImpl : public torch::nn::Module
{
public:
  static constexpr int64_t BlockSize = 4;
  static constexpr int64_t Width = 48;
  static constexpr int64_t SearchRadius = 3; ///< pixels
  static constexpr int64_t ContrastWindow = 15; ///< pixels
  static constexpr double ContrastFloor = 0.1; ///< standard deviation below which a window counts as flat

  FineUpdateBlockImpl();
  /** fixed and moving (N, 1, H, W), normalised as the network's inputs; flow (N, 2, H, W) in pixels,
   *  fixed(x) ~ moving(x + u(x)). Returns the flow after each of `iterations` updates. Any H and W. */
  std::vector<torch::Tensor> forward(const torch::Tensor & fixed, const torch::Tensor & moving, const torch::Tensor & flow,
                                     int iterations);
  /** The same for images already through PrepareImages, so that a sequence prepares its reference once. */
  std::vector<torch::Tensor> Update(const torch::Tensor & preparedFixed, const torch::Tensor & preparedMoving,
                                    const torch::Tensor & flow, int iterations);

  /** What the block sees of normalised images (N, 1, H, W): clamped to [-1, 1] and divided by their LocalContrast. */
  static torch::Tensor PrepareImages(const torch::Tensor & images);

  /** (N, (2r + 1)^2, H / 4, W / 4): each block's mean squared difference for each offset, rows of offsets first;
   *  H and W multiples of BlockSize. */
  static torch::Tensor MatchingCosts(const torch::Tensor & fixed, const torch::Tensor & warped);

  /** (N, 1, H, W) less its mean over each ContrastWindow, over its standard deviation there (at least ContrastFloor):
   *  speckle of any contrast looks alike, and flat areas stay near zero. */
  static torch::Tensor LocalContrast(const torch::Tensor & images);

private:
  torch::nn::Sequential m_Layers{ nullptr };
};
TORCH_MODULE(FineUpdateBlock);

} // namespace uraft

#endif
