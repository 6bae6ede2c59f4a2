#include "uraftForwardBackwardConfidence.h"

#include "uraftImageIO.h"
#include "uraftSpatialTransformer.h"
#include "uraftTensorImageBridge.h"

#include <stdexcept>

namespace uraft
{

torch::Tensor
ForwardBackwardConfidence(const torch::Tensor & forward, const torch::Tensor & backward)
{
  if (forward.dim() != 3 || forward.size(0) != 2 || forward.sizes() != backward.sizes())
  {
    throw std::invalid_argument("forward and backward flows must be (2, H, W) of one size");
  }
  torch::NoGradGuard noGradient;
  const auto backwardAtTarget = WarpImage(backward.unsqueeze(0), forward.unsqueeze(0)).squeeze(0);
  const auto mismatch = (forward + backwardAtTarget).pow(2).sum(0);
  const auto tolerance =
    ConfidenceTolerance::Alpha * (forward.pow(2).sum(0) + backwardAtTarget.pow(2).sum(0)) + ConfidenceTolerance::Beta;
  // Where x + u_f(x) leaves the image the backward field says nothing: no confidence.
  const auto height = forward.size(1);
  const auto width = forward.size(2);
  const auto x = torch::arange(width, forward.options()).view({ 1, width }) + forward[0];
  const auto y = torch::arange(height, forward.options()).view({ height, 1 }) + forward[1];
  const auto inside = (x >= 0) & (x <= width - 1) & (y >= 0) & (y <= height - 1);
  return torch::exp(-mismatch / tolerance) * inside.to(forward.scalar_type());
}

ImageType::Pointer
ForwardBackwardConfidence(const DisplacementFieldType * forward, const DisplacementFieldType * backward)
{
  if (!SameGrid(forward, backward))
  {
    throw std::invalid_argument("forward and backward fields must lie on one grid");
  }
  return TensorToImage(ForwardBackwardConfidence(DisplacementFieldToFlow(forward), DisplacementFieldToFlow(backward)),
                       forward);
}

ImageType::Pointer
RegistrationConfidence(RegistrationMethod & method, const ImageType * fixed, const ImageType * moving,
                       const DisplacementFieldType * forward)
{
  const ImageType::Pointer movingOnGrid = ResampleOntoGrid(moving, fixed);
  const DisplacementFieldType::Pointer backward = method.Register(movingOnGrid, fixed, nullptr);
  return ForwardBackwardConfidence(forward, backward);
}

} // namespace uraft
