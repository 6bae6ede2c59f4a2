#include "uraftFeatureEncoder.h"

namespace uraft
{
namespace
{

torch::nn::AnyModule
MakeNorm(NormalizationLayer norm, int channels)
{
  switch (norm)
  {
    case NormalizationLayer::Instance:
      return torch::nn::AnyModule(torch::nn::InstanceNorm2d(torch::nn::InstanceNorm2dOptions(channels)));
    case NormalizationLayer::Batch:
      return torch::nn::AnyModule(torch::nn::BatchNorm2d(channels));
    case NormalizationLayer::None:
      break;
  }
  return torch::nn::AnyModule(torch::nn::Identity());
}

torch::nn::Conv2d
Conv(int in, int out, int kernel, int stride = 1)
{
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2));
}

torch::nn::Sequential
MakeDownsample(int in, int out, NormalizationLayer norm, int stride)
{
  if (stride == 1 && in == out)
  {
    return nullptr;
  }
  torch::nn::Sequential downsample;
  downsample->push_back(Conv(in, out, 1, stride));
  downsample->push_back(MakeNorm(norm, out));
  return downsample;
}

} // namespace

ResidualBlockImpl::ResidualBlockImpl(int inputChannels, int outputChannels, NormalizationLayer norm, int stride)
  : m_Conv1(register_module("conv1", Conv(inputChannels, outputChannels, 3, stride)))
  , m_Conv2(register_module("conv2", Conv(outputChannels, outputChannels, 3)))
  , m_Norm1(MakeNorm(norm, outputChannels))
  , m_Norm2(MakeNorm(norm, outputChannels))
  , m_Downsample(MakeDownsample(inputChannels, outputChannels, norm, stride))
{
  register_module("norm1", m_Norm1.ptr());
  register_module("norm2", m_Norm2.ptr());
  if (m_Downsample)
  {
    register_module("downsample", m_Downsample);
  }
}

torch::Tensor
ResidualBlockImpl::forward(torch::Tensor x)
{
  auto y = torch::relu(m_Norm1.forward(m_Conv1(x)));
  y = torch::relu(m_Norm2.forward(m_Conv2(y)));
  if (m_Downsample)
  {
    x = m_Downsample->forward(x);
  }
  return torch::relu(x + y);
}

BottleneckBlockImpl::BottleneckBlockImpl(int inputChannels, int outputChannels, NormalizationLayer norm, int stride)
  : m_Conv1(register_module("conv1", Conv(inputChannels, outputChannels / 4, 1)))
  , m_Conv2(register_module("conv2", Conv(outputChannels / 4, outputChannels / 4, 3, stride)))
  , m_Conv3(register_module("conv3", Conv(outputChannels / 4, outputChannels, 1)))
  , m_Norm1(MakeNorm(norm, outputChannels / 4))
  , m_Norm2(MakeNorm(norm, outputChannels / 4))
  , m_Norm3(MakeNorm(norm, outputChannels))
  , m_Downsample(MakeDownsample(inputChannels, outputChannels, norm, stride))
{
  register_module("norm1", m_Norm1.ptr());
  register_module("norm2", m_Norm2.ptr());
  register_module("norm3", m_Norm3.ptr());
  if (m_Downsample)
  {
    register_module("downsample", m_Downsample);
  }
}

torch::Tensor
BottleneckBlockImpl::forward(torch::Tensor x)
{
  auto y = torch::relu(m_Norm1.forward(m_Conv1(x)));
  y = torch::relu(m_Norm2.forward(m_Conv2(y)));
  y = torch::relu(m_Norm3.forward(m_Conv3(y)));
  if (m_Downsample)
  {
    x = m_Downsample->forward(x);
  }
  return torch::relu(x + y);
}

FeatureEncoderImpl::FeatureEncoderImpl(RAFTVariant variant,
                                       int inputChannels,
                                       int outputDimension,
                                       NormalizationLayer norm)
{
  const bool small = variant == RAFTVariant::Small;
  const int widths[3] = { small ? 32 : 64, small ? 64 : 96, small ? 96 : 128 };
  m_Stem = register_module("stem", Conv(inputChannels, widths[0], 7, 2));
  m_StemNorm = MakeNorm(norm, widths[0]);
  register_module("stem_norm", m_StemNorm.ptr());

  m_Layers = torch::nn::Sequential();
  int channels = widths[0];
  for (int layer = 0; layer < 3; ++layer)
  {
    const int stride = layer == 0 ? 1 : 2;
    for (int block = 0; block < 2; ++block)
    {
      const int blockStride = block == 0 ? stride : 1;
      if (small)
      {
        m_Layers->push_back(BottleneckBlock(channels, widths[layer], norm, blockStride));
      }
      else
      {
        m_Layers->push_back(ResidualBlock(channels, widths[layer], norm, blockStride));
      }
      channels = widths[layer];
    }
  }
  register_module("layers", m_Layers);
  m_Projection = register_module("projection", Conv(channels, outputDimension, 1));

  for (auto & module : modules(/*include_self=*/false))
  {
    if (auto * conv = module->as<torch::nn::Conv2d>())
    {
      torch::nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanOut, torch::kReLU);
      torch::nn::init::zeros_(conv->bias);
    }
  }
}

torch::Tensor
FeatureEncoderImpl::forward(torch::Tensor x)
{
  x = torch::relu(m_StemNorm.forward(m_Stem(x)));
  x = m_Layers->forward(x);
  return m_Projection(x);
}

} // namespace uraft
