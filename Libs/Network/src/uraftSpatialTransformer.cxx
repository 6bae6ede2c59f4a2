#include "uraftSpatialTransformer.h"

#include "uraftCorrelationPyramid.h"

namespace uraft
{

namespace F = torch::nn::functional;

torch::Tensor
WarpImage(const torch::Tensor & images, const torch::Tensor & flow)
{
  const auto height = images.size(2);
  const auto width = images.size(3);
  auto positions = CoordinateGrid(flow.size(0), height, width, flow.options()) + flow;
  auto x = positions.select(1, 0) * (2.0 / std::max<int64_t>(width - 1, 1)) - 1.0;
  auto y = positions.select(1, 1) * (2.0 / std::max<int64_t>(height - 1, 1)) - 1.0;
  return F::grid_sample(images,
                        torch::stack({ x, y }, -1),
                        F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kBorder).align_corners(true));
}

torch::Tensor
InsideFrameMask(const torch::Tensor & flow)
{
  torch::NoGradGuard noGrad;
  auto positions = CoordinateGrid(flow.size(0), flow.size(2), flow.size(3), flow.options()) + flow;
  const auto x = positions.select(1, 0);
  const auto y = positions.select(1, 1);
  const auto inside = (x >= 0) & (x <= flow.size(3) - 1) & (y >= 0) & (y <= flow.size(2) - 1);
  return inside.unsqueeze(1).to(flow.scalar_type());
}

} // namespace uraft
