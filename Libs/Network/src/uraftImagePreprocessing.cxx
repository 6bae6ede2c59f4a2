#include "uraftImagePreprocessing.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace uraft
{

namespace F = torch::nn::functional;

namespace
{

/** The q-quantile (q in [0, 1]) with linear interpolation between order statistics, as torch::quantile, found by
 *  selection: torch::quantile sorts, which took a third of a 256 x 256 frame's inference. Reorders `values`. */
double
Quantile(std::vector<float> & values, double q)
{
  const double position = q * static_cast<double>(values.size() - 1);
  const auto lower = static_cast<std::ptrdiff_t>(std::floor(position));
  std::nth_element(values.begin(), values.begin() + lower, values.end());
  const double below = values[lower];
  if (lower + 1 >= static_cast<std::ptrdiff_t>(values.size()))
  {
    return below;
  }
  const double above = *std::min_element(values.begin() + lower + 1, values.end());
  return below + (position - static_cast<double>(lower)) * (above - below);
}

} // namespace

torch::Tensor
NormalizeIntensity(const torch::Tensor & images, const IntensityNormalization & normalization)
{
  const auto n = images.size(0);
  auto flat = images.reshape({ n, -1 }).to(torch::kFloat);
  auto valid = torch::isfinite(flat);
  auto lowerQuantile = torch::empty({ n, 1 }, flat.options());
  auto upperQuantile = torch::empty({ n, 1 }, flat.options());
  for (int64_t i = 0; i < n; ++i)
  {
    auto values = flat[i].masked_select(valid[i]);
    if (values.numel() == 0)
    {
      lowerQuantile[i] = 0.0;
      upperQuantile[i] = 0.0;
      continue;
    }
    // A strided subsample keeps the percentile cheap on large frames.
    const int64_t stride = std::max<int64_t>(1, values.numel() / 65536);
    const auto sample = values.slice(0, 0, values.numel(), stride).to(torch::kCPU).contiguous();
    std::vector<float> buffer(sample.data_ptr<float>(), sample.data_ptr<float>() + sample.numel());
    lowerQuantile[i] = Quantile(buffer, normalization.lowerPercentile / 100.0);
    upperQuantile[i] = Quantile(buffer, normalization.upperPercentile / 100.0);
  }
  auto range = upperQuantile - lowerQuantile;
  auto scale = torch::where(range > 1e-6, 2.0 / range, torch::zeros_like(range));
  auto normalized = (torch::where(valid, flat, lowerQuantile) - lowerQuantile) * scale - 1.0;
  normalized = torch::where(range > 1e-6, normalized, torch::zeros_like(normalized));
  return normalized.reshape(images.sizes());
}

torch::Tensor
PadToMultiple(const torch::Tensor & images, int64_t multiple, Padding & padding)
{
  padding.bottom = (multiple - images.size(2) % multiple) % multiple;
  padding.right = (multiple - images.size(3) % multiple) % multiple;
  if (padding.bottom == 0 && padding.right == 0)
  {
    return images;
  }
  return F::pad(images, F::PadFuncOptions({ 0, padding.right, 0, padding.bottom }).mode(torch::kReplicate));
}

torch::Tensor
Unpad(const torch::Tensor & images, const Padding & padding)
{
  return images.slice(2, 0, images.size(2) - padding.bottom).slice(3, 0, images.size(3) - padding.right);
}

torch::Tensor
ResizeImages(const torch::Tensor & images, int64_t height, int64_t width)
{
  TORCH_CHECK(images.dim() == 4, "expected (N, C, H, W) images");
  if (images.size(2) == height && images.size(3) == width)
  {
    return images;
  }
  const bool shrinks = height < images.size(2) || width < images.size(3);
  return torch::nn::functional::interpolate(images,
                                            torch::nn::functional::InterpolateFuncOptions()
                                              .size(std::vector<int64_t>{ height, width })
                                              .mode(torch::kBilinear)
                                              .align_corners(false)
                                              .antialias(shrinks));
}

torch::Tensor
ResizeFlows(const torch::Tensor & flows, int64_t height, int64_t width)
{
  TORCH_CHECK(flows.dim() == 4 && flows.size(1) == 2, "expected (N, 2, H, W) flows");
  if (flows.size(2) == height && flows.size(3) == width)
  {
    return flows;
  }
  const auto factors = torch::tensor({ static_cast<double>(width) / static_cast<double>(flows.size(3)),
                                       static_cast<double>(height) / static_cast<double>(flows.size(2)) },
                                     flows.options())
                         .view({ 1, 2, 1, 1 });
  return ResizeImages(flows, height, width) * factors;
}

} // namespace uraft
