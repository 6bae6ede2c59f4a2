#include "uraftUpdateBlock.h"

namespace uraft
{
namespace
{

torch::nn::Conv2d
Conv(int in, int out, int kernel)
{
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).padding(kernel / 2));
}

} // namespace

MotionEncoderImpl::MotionEncoderImpl(const RAFTConfiguration & configuration)
{
  const bool small = configuration.variant == RAFTVariant::Small;
  const int correlationChannels = configuration.CorrelationChannels();
  m_Correlation = torch::nn::Sequential();
  int correlationOut;
  if (small)
  {
    m_Correlation->push_back(Conv(correlationChannels, 96, 1));
    m_Correlation->push_back(torch::nn::ReLU());
    correlationOut = 96;
  }
  else
  {
    m_Correlation->push_back(Conv(correlationChannels, 256, 1));
    m_Correlation->push_back(torch::nn::ReLU());
    m_Correlation->push_back(Conv(256, 192, 3));
    m_Correlation->push_back(torch::nn::ReLU());
    correlationOut = 192;
  }
  const int flowHidden = small ? 64 : 128;
  const int flowOut = small ? 32 : 64;
  m_Flow = torch::nn::Sequential(Conv(2, flowHidden, 7), torch::nn::ReLU(), Conv(flowHidden, flowOut, 3), torch::nn::ReLU());
  const int fused = small ? 80 : 126;
  m_Fuse = Conv(correlationOut + flowOut, fused, 3);
  m_OutputChannels = fused + 2;
  register_module("correlation", m_Correlation);
  register_module("flow", m_Flow);
  register_module("fuse", m_Fuse);
}

torch::Tensor
MotionEncoderImpl::forward(const torch::Tensor & flow, const torch::Tensor & correlation)
{
  auto motion = torch::relu(m_Fuse(torch::cat({ m_Correlation->forward(correlation), m_Flow->forward(flow) }, 1)));
  return torch::cat({ motion, flow }, 1);
}

FlowHeadImpl::FlowHeadImpl(int inputChannels, int hiddenChannels)
  : m_Conv1(register_module("conv1", Conv(inputChannels, hiddenChannels, 3)))
  , m_Conv2(register_module("conv2", Conv(hiddenChannels, 2, 3)))
{}

torch::Tensor
FlowHeadImpl::forward(const torch::Tensor & hidden)
{
  return m_Conv2(torch::relu(m_Conv1(hidden)));
}

UpdateBlockImpl::UpdateBlockImpl(const RAFTConfiguration & configuration)
{
  m_MotionEncoder = register_module("motion_encoder", MotionEncoder(configuration));
  const int gruInput = m_MotionEncoder->OutputChannels() + configuration.contextDimension;
  const int hidden = configuration.hiddenDimension;
  if (configuration.variant == RAFTVariant::Small)
  {
    m_GRU = register_module("gru", ConvGRU(hidden, gruInput));
    m_FlowHead = register_module("flow_head", FlowHead(hidden, 128));
  }
  else
  {
    m_SeparableGRU = register_module("gru", SeparableConvGRU(hidden, gruInput));
    m_FlowHead = register_module("flow_head", FlowHead(hidden, 256));
    m_Mask = register_module("mask", torch::nn::Sequential(Conv(hidden, 256, 3), torch::nn::ReLU(), Conv(256, 64 * 9, 1)));
  }
}

UpdateStep
UpdateBlockImpl::forward(const torch::Tensor & hidden,
                         const torch::Tensor & context,
                         const torch::Tensor & correlation,
                         const torch::Tensor & flow)
{
  auto input = torch::cat({ context, m_MotionEncoder(flow, correlation) }, 1);
  UpdateStep step;
  step.hidden = m_GRU ? m_GRU(hidden, input) : m_SeparableGRU(hidden, input);
  step.flowDelta = m_FlowHead(step.hidden);
  if (m_Mask)
  {
    // Scaled as in RAFT to balance the mask's gradients against the flow head's.
    step.upsampleMask = 0.25 * m_Mask->forward(step.hidden);
  }
  return step;
}

} // namespace uraft
