#include "uraftCorrelationPyramid.h"

#include <cmath>

namespace uraft
{

namespace F = torch::nn::functional;

torch::Tensor
BilinearSample(const torch::Tensor & image, const torch::Tensor & grid)
{
  const auto height = image.size(2);
  const auto width = image.size(3);
  // align_corners=true maps -1 and 1 to the centres of the first and last pixels.
  auto x = grid.select(-1, 0) * (2.0 / std::max<int64_t>(width - 1, 1)) - 1.0;
  auto y = grid.select(-1, 1) * (2.0 / std::max<int64_t>(height - 1, 1)) - 1.0;
  return F::grid_sample(image,
                        torch::stack({ x, y }, -1),
                        F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kZeros).align_corners(true));
}

torch::Tensor
CoordinateGrid(int64_t batch, int64_t height, int64_t width, const torch::TensorOptions & options)
{
  auto ys = torch::arange(height, options);
  auto xs = torch::arange(width, options);
  auto grids = torch::meshgrid({ ys, xs }, "ij");
  return torch::stack({ grids[1], grids[0] }, 0).unsqueeze(0).expand({ batch, 2, height, width });
}

torch::Tensor
AllPairsCorrelation(const torch::Tensor & fixedFeatures, const torch::Tensor & movingFeatures)
{
  const auto batch = fixedFeatures.size(0);
  const auto dimension = fixedFeatures.size(1);
  // Scaling the smaller operand and a contiguous (N, h w, D) layout keep the product on BLAS's fast path: several
  // times faster than scaling the (h w)^2 result of a transposed view.
  auto fixed = (fixedFeatures / std::sqrt(static_cast<double>(dimension)))
                 .reshape({ batch, dimension, fixedFeatures.size(2) * fixedFeatures.size(3) })
                 .transpose(1, 2)
                 .contiguous();
  auto moving = movingFeatures.reshape({ batch, dimension, movingFeatures.size(2) * movingFeatures.size(3) });
  return torch::matmul(fixed, moving);
}

CorrelationPyramid::CorrelationPyramid(const torch::Tensor & fixedFeatures,
                                       const torch::Tensor & movingFeatures,
                                       int levels,
                                       int radius)
  : m_Radius(radius)
  , m_Batch(fixedFeatures.size(0))
  , m_Height(fixedFeatures.size(2))
  , m_Width(fixedFeatures.size(3))
{
  auto moving = movingFeatures;
  for (int level = 0; level < levels; ++level)
  {
    if (level > 0)
    {
      moving = F::avg_pool2d(moving, F::AvgPool2dFuncOptions(2).stride(2));
    }
    m_Levels.push_back(AllPairsCorrelation(fixedFeatures, moving)
                         .reshape({ m_Batch * m_Height * m_Width, 1, moving.size(2), moving.size(3) }));
  }
}

torch::Tensor
CorrelationPyramid::Lookup(const torch::Tensor & coordinates) const
{
  const int window = 2 * m_Radius + 1;
  auto delta = torch::linspace(-m_Radius, m_Radius, window, coordinates.options());
  auto offsets = torch::meshgrid({ delta, delta }, "ij");
  // (window, window, 2) offsets, x then y
  auto offset = torch::stack({ offsets[1], offsets[0] }, -1).view({ 1, window, window, 2 });
  auto centres = coordinates.permute({ 0, 2, 3, 1 }).reshape({ m_Batch * m_Height * m_Width, 1, 1, 2 });

  std::vector<torch::Tensor> samples;
  samples.reserve(m_Levels.size());
  for (size_t level = 0; level < m_Levels.size(); ++level)
  {
    auto grid = centres / std::pow(2.0, static_cast<double>(level)) + offset;
    auto sampled = BilinearSample(m_Levels[level], grid); // (N H W, 1, window, window)
    samples.push_back(sampled.view({ m_Batch, m_Height, m_Width, window * window }));
  }
  return torch::cat(samples, -1).permute({ 0, 3, 1, 2 }).contiguous();
}

double
CorrelationPyramid::MemoryBytes(int64_t batch, int64_t height, int64_t width, int levels)
{
  const double pixels = static_cast<double>(height) * static_cast<double>(width);
  double total = 0.0;
  for (int level = 0; level < levels; ++level)
  {
    total += pixels * pixels / std::pow(4.0, level);
  }
  return total * static_cast<double>(batch) * sizeof(float);
}

} // namespace uraft
