#include "uraftNetworkGrid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace uraft
{

namespace F = torch::nn::functional;

NetworkGrid::NetworkGrid(int64_t height, int64_t width, double scale)
  : m_Height(height)
  , m_Width(width)
  , m_Scaled{ ScaledLength(height, scale), ScaledLength(width, scale) }
{
  if (height < MinimumSize || width < MinimumSize)
  {
    throw std::runtime_error("images must be at least " + std::to_string(MinimumSize) + "x" +
                             std::to_string(MinimumSize) + " pixels");
  }
  m_Padding.bottom = PaddedLength(m_Scaled[0]) - m_Scaled[0];
  m_Padding.right = PaddedLength(m_Scaled[1]) - m_Scaled[1];
}

int64_t
NetworkGrid::ScaledLength(int64_t length, double scale)
{
  const auto rounded = static_cast<int64_t>(std::llround(static_cast<double>(length) * scale));
  return std::max(std::min(length, MinimumSize), rounded);
}

int64_t
NetworkGrid::PaddedLength(int64_t scaledLength)
{
  return std::max<int64_t>(MinimumPaddedSize, (scaledLength + 7) / 8 * 8);
}

torch::Tensor
NetworkGrid::Resample(const torch::Tensor & images) const
{
  return ResizeImages(images, m_Scaled[0], m_Scaled[1]);
}

torch::Tensor
NetworkGrid::Pad(const torch::Tensor & images) const
{
  if (m_Padding.bottom == 0 && m_Padding.right == 0)
  {
    return images;
  }
  return F::pad(images, F::PadFuncOptions({ 0, m_Padding.right, 0, m_Padding.bottom }).mode(torch::kReplicate));
}

torch::Tensor
NetworkGrid::FlowsToNetwork(const torch::Tensor & flows) const
{
  return Pad(ResizeFlows(flows, m_Scaled[0], m_Scaled[1]));
}

torch::Tensor
NetworkGrid::FlowsFromNetwork(const torch::Tensor & flows) const
{
  return ResizeFlows(Unpad(flows, m_Padding), m_Height, m_Width);
}

} // namespace uraft
