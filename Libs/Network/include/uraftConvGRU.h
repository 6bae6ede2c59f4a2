#ifndef uraftConvGRU_h
#define uraftConvGRU_h

#include <torch/torch.h>

namespace uraft
{

/** Convolutional GRU with 3x3 gates (RAFT small). */
class ConvGRUImpl : public torch::nn::Module
{
public:
  ConvGRUImpl(int hiddenChannels, int inputChannels);
  torch::Tensor forward(const torch::Tensor & hidden, const torch::Tensor & input);

private:
  torch::nn::Conv2d m_Update{ nullptr }, m_Reset{ nullptr }, m_Candidate{ nullptr };
};
TORCH_MODULE(ConvGRU);

/** Separable convolutional GRU: a 1x5 pass then a 5x1 pass (RAFT full). */
class SeparableConvGRUImpl : public torch::nn::Module
{
public:
  SeparableConvGRUImpl(int hiddenChannels, int inputChannels);
  torch::Tensor forward(torch::Tensor hidden, const torch::Tensor & input);

private:
  torch::nn::Conv2d m_UpdateHorizontal{ nullptr }, m_ResetHorizontal{ nullptr }, m_CandidateHorizontal{ nullptr };
  torch::nn::Conv2d m_UpdateVertical{ nullptr }, m_ResetVertical{ nullptr }, m_CandidateVertical{ nullptr };
};
TORCH_MODULE(SeparableConvGRU);

} // namespace uraft

#endif
