#include "uraftUnsupervisedLoss.h"

#include "uraftCensusLoss.h"
#include "uraftSpatialTransformer.h"

#include <cmath>

namespace uraft
{

namespace F = torch::nn::functional;

namespace
{

constexpr int WindowSize = 11;
constexpr double WindowSigma = 1.5;
const double ScaleWeights[5] = { 0.0448, 0.2856, 0.3001, 0.2363, 0.1333 };

torch::Tensor
GaussianWindow(const torch::TensorOptions & options)
{
  auto coordinates = torch::arange(WindowSize, options) - (WindowSize - 1) / 2.0;
  auto g = torch::exp(-(coordinates * coordinates) / (2.0 * WindowSigma * WindowSigma));
  g = g / g.sum();
  return torch::outer(g, g).view({ 1, 1, WindowSize, WindowSize });
}

/** Mean SSIM and mean contrast-structure term per image, over the valid part of the window. */
std::pair<torch::Tensor, torch::Tensor>
SSIMAndContrastStructure(const torch::Tensor & x, const torch::Tensor & y, const torch::Tensor & window, double dataRange)
{
  const double c1 = std::pow(0.01 * dataRange, 2);
  const double c2 = std::pow(0.03 * dataRange, 2);
  auto filter = [&](const torch::Tensor & t) { return F::conv2d(t, window); };
  auto muX = filter(x);
  auto muY = filter(y);
  auto sigmaXX = filter(x * x) - muX * muX;
  auto sigmaYY = filter(y * y) - muY * muY;
  auto sigmaXY = filter(x * y) - muX * muY;
  auto contrastStructure = (2.0 * sigmaXY + c2) / (sigmaXX + sigmaYY + c2);
  auto luminance = (2.0 * muX * muY + c1) / (muX * muX + muY * muY + c1);
  return { (luminance * contrastStructure).mean({ 1, 2, 3 }), contrastStructure.mean({ 1, 2, 3 }) };
}

} // namespace

int
MaximumSSIMScales(int64_t height, int64_t width)
{
  // Odd sizes round up when halved (ceil-mode pooling), so 161 px gives 81, 41, 21 and 11 px.
  int64_t side = std::min(height, width);
  int scales = 0;
  while (scales < 5 && side >= WindowSize)
  {
    ++scales;
    side = (side + 1) / 2;
  }
  return scales;
}

torch::Tensor
MultiScaleSSIM(const torch::Tensor & x, const torch::Tensor & y, int scales, double dataRange)
{
  const int available = MaximumSSIMScales(x.size(2), x.size(3));
  TORCH_CHECK(available > 0, "images are smaller than the 11x11 SSIM window");
  if (scales <= 0 || scales > available)
  {
    scales = available;
  }
  double weightSum = 0.0;
  for (int s = 0; s < scales; ++s)
  {
    weightSum += ScaleWeights[s];
  }
  const auto window = GaussianWindow(x.options());
  auto a = x;
  auto b = y;
  auto result = torch::ones({ x.size(0) }, x.options());
  for (int s = 0; s < scales; ++s)
  {
    auto [ssim, contrastStructure] = SSIMAndContrastStructure(a, b, window, dataRange);
    // Clamped away from zero: fractional powers of non-positive values have no useful gradient.
    auto term = (s + 1 == scales ? ssim : contrastStructure).clamp_min(1e-6);
    result = result * torch::pow(term, ScaleWeights[s] / weightSum);
    if (s + 1 < scales)
    {
      a = F::avg_pool2d(a, F::AvgPool2dFuncOptions(2).stride(2).ceil_mode(true));
      b = F::avg_pool2d(b, F::AvgPool2dFuncOptions(2).stride(2).ceil_mode(true));
    }
  }
  return result;
}

torch::Tensor
Smoothness(const torch::Tensor & flow, const torch::Tensor & image, double edgeAwareness)
{
  auto dx = (flow.slice(3, 1) - flow.slice(3, 0, -1)).abs();
  auto dy = (flow.slice(2, 1) - flow.slice(2, 0, -1)).abs();
  if (image.defined() && edgeAwareness > 0.0)
  {
    auto ix = (image.slice(3, 1) - image.slice(3, 0, -1)).abs().mean(1, true);
    auto iy = (image.slice(2, 1) - image.slice(2, 0, -1)).abs().mean(1, true);
    dx = dx * torch::exp(-edgeAwareness * ix);
    dy = dy * torch::exp(-edgeAwareness * iy);
  }
  return dx.mean() + dy.mean();
}

torch::Tensor
IterationWeightedMean(int iterations, double gamma, const std::function<torch::Tensor(int)> & term)
{
  TORCH_CHECK(iterations > 0, "no iteration to weight");
  torch::Tensor total;
  double weights = 0.0;
  for (int i = 0; i < iterations; ++i)
  {
    const double weight = std::pow(gamma, iterations - 1 - i);
    total = total.defined() ? total + weight * term(i) : weight * term(i);
    weights += weight;
  }
  return total / weights;
}

LossValue
DirectionalLoss(const std::vector<torch::Tensor> & flows,
                const torch::Tensor & fixed,
                const torch::Tensor & moving,
                const UnsupervisedLossOptions & options)
{
  TORCH_CHECK(!flows.empty(), "no flow to evaluate");
  auto toUnitRange = [](const torch::Tensor & t) { return ((t + 1.0) * 0.5).clamp(0.0, 1.0); };
  const auto fixedUnit = toUnitRange(fixed);
  const auto n = static_cast<int>(flows.size());
  LossValue value;
  value.total = IterationWeightedMean(n, options.gamma, [&](int i) {
    const auto warpedMoving = WarpImage(moving, flows[i]);
    auto warped = toUnitRange(warpedMoving);
    auto dissimilarity = 1.0 - MultiScaleSSIM(fixedUnit, warped, options.scales).mean();
    auto smoothness = Smoothness(flows[i], fixed, options.edgeAwareness);
    if (i + 1 == n)
    {
      value.similarity = dissimilarity.item<double>();
      value.smoothness = smoothness.item<double>();
    }
    auto term = dissimilarity + options.smoothnessWeight * smoothness;
    if (options.censusWeight > 0.0)
    {
      term = term + options.censusWeight * CensusLoss(fixed, warpedMoving, InsideFrameMask(flows[i]));
    }
    return term;
  });
  return value;
}

} // namespace uraft
