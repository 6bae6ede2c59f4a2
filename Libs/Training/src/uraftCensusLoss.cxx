#include "uraftCensusLoss.h"

#include <cmath>

namespace uraft
{

namespace F = torch::nn::functional;

torch::Tensor
CensusTransform(const torch::Tensor & images)
{
  TORCH_CHECK(images.dim() == 4 && images.size(1) == 1, "census transform of (N, 1, H, W) images");
  constexpr int radius = CensusPatchSize / 2;
  const int64_t n = images.size(0);
  const int64_t height = images.size(2);
  const int64_t width = images.size(3);
  const auto padded = F::pad(images, F::PadFuncOptions({ radius, radius, radius, radius }).mode(torch::kReplicate));
  const auto neighbours =
    F::unfold(padded, F::UnfoldFuncOptions(CensusPatchSize)).view({ n, CensusPatchSize * CensusPatchSize, height, width });
  const auto differences = neighbours - images;
  const auto range = std::get<0>(images.flatten(1).max(1)) - std::get<0>(images.flatten(1).min(1));
  const auto floor = (1e-3 * range).detach().view({ n, 1, 1, 1 });
  // The absolute 1e-12 keeps a flat crop (black borders, water) at 0 / a small number instead of 0 / 0.
  const auto scale = differences.pow(2).mean(1, true) + floor.pow(2) + 1e-12;
  return differences / torch::sqrt(0.81 * scale + differences.pow(2));
}

torch::Tensor
CensusLoss(const torch::Tensor & fixed, const torch::Tensor & warped, const torch::Tensor & valid)
{
  TORCH_CHECK(fixed.sizes() == warped.sizes(), "census loss of images of different shapes");
  const auto q = CensusTransform(fixed) - CensusTransform(warped);
  const auto squared = q.pow(2);
  const auto distance = (squared / (0.1 + squared)).mean(1, true);
  const auto penalty = torch::pow(distance + 0.01, 0.4) - std::pow(0.01, 0.4);
  constexpr int radius = CensusPatchSize / 2;
  auto mask = torch::zeros_like(distance);
  mask.slice(2, radius, -radius).slice(3, radius, -radius).fill_(1.0);
  if (valid.defined())
  {
    mask = mask * valid.detach();
  }
  return (penalty * mask).sum() / mask.sum().clamp_min(1.0);
}

} // namespace uraft
