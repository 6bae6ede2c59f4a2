#ifndef uraftFeatureEncoder_h
#define uraftFeatureEncoder_h

#include "uraftRAFTConfiguration.h"

#include <torch/torch.h>

namespace uraft
{

enum class NormalizationLayer
{
  None,
  Instance,
  Batch
};

/** Residual block of RAFT's full encoder: two 3x3 convolutions. */
class ResidualBlockImpl : public torch::nn::Module
{
public:
  ResidualBlockImpl(int inputChannels, int outputChannels, NormalizationLayer norm, int stride);
  torch::Tensor forward(torch::Tensor x);

private:
  torch::nn::Conv2d m_Conv1{ nullptr }, m_Conv2{ nullptr };
  torch::nn::AnyModule m_Norm1, m_Norm2;
  torch::nn::Sequential m_Downsample{ nullptr };
};
TORCH_MODULE(ResidualBlock);

/** Bottleneck block of RAFT's small encoder: 1x1, 3x3, 1x1 convolutions at a quarter of the width. */
class BottleneckBlockImpl : public torch::nn::Module
{
public:
  BottleneckBlockImpl(int inputChannels, int outputChannels, NormalizationLayer norm, int stride);
  torch::Tensor forward(torch::Tensor x);

private:
  torch::nn::Conv2d m_Conv1{ nullptr }, m_Conv2{ nullptr }, m_Conv3{ nullptr };
  torch::nn::AnyModule m_Norm1, m_Norm2, m_Norm3;
  torch::nn::Sequential m_Downsample{ nullptr };
};
TORCH_MODULE(BottleneckBlock);

/** Feature or context encoder: an image (N, C, H, W) to features at 1/8 resolution (N, D, H/8, W/8).
 *  Small variant: bottleneck blocks 32-64-96; full variant: residual blocks 64-96-128. */
class FeatureEncoderImpl : public torch::nn::Module
{
public:
  FeatureEncoderImpl(RAFTVariant variant, int inputChannels, int outputDimension, NormalizationLayer norm);
  torch::Tensor forward(torch::Tensor x);

private:
  torch::nn::Conv2d m_Stem{ nullptr };
  torch::nn::AnyModule m_StemNorm;
  torch::nn::Sequential m_Layers{ nullptr };
  torch::nn::Conv2d m_Projection{ nullptr };
};
TORCH_MODULE(FeatureEncoder);

} // namespace uraft

#endif
