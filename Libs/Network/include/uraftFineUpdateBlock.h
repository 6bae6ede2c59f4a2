#ifndef uraftFineUpdateBlock_h
#define uraftFineUpdateBlock_h

#include <torch/torch.h>

#include <vector>

namespace uraft
{

/** A learned update of a flow at the images' own resolution, after RAFT's 1/8-resolution estimate. Each iteration
 *  warps the moving image by the current flow and predicts a correction from the fixed image, the warped one and
 *  their difference, as one step of a learned Lucas-Kanade would; the network's grid is too coarse for the
 *  sub-pixel motion of speckle. It sees 4 x 4 blocks of pixels as channels (pixel unshuffle), through dilated
 *  convolutions that reach about 66 pixels. */
class FineUpdateBlockImpl : public torch::nn::Module
{
public:
  static constexpr int64_t BlockSize = 4;
  static constexpr int64_t Width = 48;

  FineUpdateBlockImpl();
  /** fixed and moving (N, 1, H, W), normalised as the network's inputs; flow (N, 2, H, W) in pixels,
   *  fixed(x) ~ moving(x + u(x)). Returns the flow after each of `iterations` updates. Any H and W. */
  std::vector<torch::Tensor> forward(const torch::Tensor & fixed, const torch::Tensor & moving, const torch::Tensor & flow,
                                     int iterations);

private:
  torch::nn::Sequential m_Layers{ nullptr };
};
TORCH_MODULE(FineUpdateBlock);

} // namespace uraft

#endif
