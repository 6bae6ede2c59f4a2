#ifndef uraftUpdateBlock_h
#define uraftUpdateBlock_h

#include "uraftConvGRU.h"
#include "uraftRAFTConfiguration.h"

#include <torch/torch.h>

namespace uraft
{

/** What one refinement step produces. */
struct UpdateStep
{
  torch::Tensor hidden;      ///< new GRU state
  torch::Tensor flowDelta;   ///< (N, 2, H/8, W/8) in feature pixels
  torch::Tensor upsampleMask; ///< (N, 64*9, H/8, W/8) convex-upsampling weights; undefined for the small variant
};

/** Encodes the correlation lookup and the current flow into motion features. */
class MotionEncoderImpl : public torch::nn::Module
{
public:
  explicit MotionEncoderImpl(const RAFTConfiguration & configuration);
  torch::Tensor forward(const torch::Tensor & flow, const torch::Tensor & correlation);
  int OutputChannels() const { return m_OutputChannels; }

private:
  torch::nn::Sequential m_Correlation{ nullptr };
  torch::nn::Sequential m_Flow{ nullptr };
  torch::nn::Conv2d m_Fuse{ nullptr };
  int m_OutputChannels;
};
TORCH_MODULE(MotionEncoder);

/** Two convolutions predicting a flow update from the hidden state. */
class FlowHeadImpl : public torch::nn::Module
{
public:
  FlowHeadImpl(int inputChannels, int hiddenChannels);
  torch::Tensor forward(const torch::Tensor & hidden);

private:
  torch::nn::Conv2d m_Conv1{ nullptr }, m_Conv2{ nullptr };
};
TORCH_MODULE(FlowHead);

/** RAFT's update operator: motion encoder, GRU (ConvGRU or separable), flow head and, for the full variant,
 *  the convex-upsampling mask head. */
class UpdateBlockImpl : public torch::nn::Module
{
public:
  explicit UpdateBlockImpl(const RAFTConfiguration & configuration);
  UpdateStep forward(const torch::Tensor & hidden,
                     const torch::Tensor & context,
                     const torch::Tensor & correlation,
                     const torch::Tensor & flow);

private:
  MotionEncoder m_MotionEncoder{ nullptr };
  ConvGRU m_GRU{ nullptr };
  SeparableConvGRU m_SeparableGRU{ nullptr };
  FlowHead m_FlowHead{ nullptr };
  torch::nn::Sequential m_Mask{ nullptr };
};
TORCH_MODULE(UpdateBlock);

} // namespace uraft

#endif
