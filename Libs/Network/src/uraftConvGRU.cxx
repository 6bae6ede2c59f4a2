#include "uraftConvGRU.h"

namespace uraft
{
namespace
{

torch::nn::Conv2d
GateConv(int in, int out, int kernelHeight, int kernelWidth)
{
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, { kernelHeight, kernelWidth })
                             .padding({ kernelHeight / 2, kernelWidth / 2 }));
}

torch::Tensor
GRUStep(const torch::Tensor & hidden,
        const torch::Tensor & input,
        torch::nn::Conv2d & update,
        torch::nn::Conv2d & reset,
        torch::nn::Conv2d & candidate)
{
  auto hx = torch::cat({ hidden, input }, 1);
  auto z = torch::sigmoid(update(hx));
  auto r = torch::sigmoid(reset(hx));
  auto q = torch::tanh(candidate(torch::cat({ r * hidden, input }, 1)));
  return (1 - z) * hidden + z * q;
}

} // namespace

ConvGRUImpl::ConvGRUImpl(int hiddenChannels, int inputChannels)
{
  const int in = hiddenChannels + inputChannels;
  m_Update = register_module("convz", GateConv(in, hiddenChannels, 3, 3));
  m_Reset = register_module("convr", GateConv(in, hiddenChannels, 3, 3));
  m_Candidate = register_module("convq", GateConv(in, hiddenChannels, 3, 3));
}

torch::Tensor
ConvGRUImpl::forward(const torch::Tensor & hidden, const torch::Tensor & input)
{
  return GRUStep(hidden, input, m_Update, m_Reset, m_Candidate);
}

SeparableConvGRUImpl::SeparableConvGRUImpl(int hiddenChannels, int inputChannels)
{
  const int in = hiddenChannels + inputChannels;
  m_UpdateHorizontal = register_module("convz1", GateConv(in, hiddenChannels, 1, 5));
  m_ResetHorizontal = register_module("convr1", GateConv(in, hiddenChannels, 1, 5));
  m_CandidateHorizontal = register_module("convq1", GateConv(in, hiddenChannels, 1, 5));
  m_UpdateVertical = register_module("convz2", GateConv(in, hiddenChannels, 5, 1));
  m_ResetVertical = register_module("convr2", GateConv(in, hiddenChannels, 5, 1));
  m_CandidateVertical = register_module("convq2", GateConv(in, hiddenChannels, 5, 1));
}

torch::Tensor
SeparableConvGRUImpl::forward(torch::Tensor hidden, const torch::Tensor & input)
{
  hidden = GRUStep(hidden, input, m_UpdateHorizontal, m_ResetHorizontal, m_CandidateHorizontal);
  return GRUStep(hidden, input, m_UpdateVertical, m_ResetVertical, m_CandidateVertical);
}

} // namespace uraft
