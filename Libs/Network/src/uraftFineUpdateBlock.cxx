#include "uraftFineUpdateBlock.h"

#include "uraftImagePreprocessing.h"
#include "uraftSpatialTransformer.h"

namespace uraft
{

namespace F = torch::nn::functional;
namespace nn = torch::nn;

FineUpdateBlockImpl::FineUpdateBlockImpl()
{
  const auto dilated = [](int64_t in, int64_t out, int64_t dilation) {
    return nn::Conv2d(nn::Conv2dOptions(in, out, 3).padding(dilation).dilation(dilation));
  };
  // Not started at zero: a zero last layer passes no gradient to the others, and such a run learned less
  // (Docs/Notebook.md, 2026-12-24).
  auto correction = nn::Conv2d(nn::Conv2dOptions(Width, 2 * BlockSize * BlockSize, 1));
  constexpr int64_t inputs = 3 * BlockSize * BlockSize + (2 * SearchRadius + 1) * (2 * SearchRadius + 1);
  m_Layers = register_module(
    "layers", nn::Sequential(dilated(inputs, Width, 1), nn::ReLU(), dilated(Width, Width, 2), nn::ReLU(),
                             dilated(Width, Width, 4), nn::ReLU(), dilated(Width, Width, 8), nn::ReLU(),
                             dilated(Width, Width, 1), nn::ReLU(), correction));
}

namespace
{
/** The mean over the window of `size` centred on each element along `dim`, clipped at the ends: differences of a
 *  running sum, twice as fast on one thread as LibTorch's average pooling, and within 1e-4 of it on 820-pixel rows
 *  of the clamped range. */
torch::Tensor
WindowMean(const torch::Tensor & x, int64_t dim, int64_t size)
{
  const int64_t length = x.size(dim);
  const auto sums = torch::cat({ torch::zeros_like(x.narrow(dim, 0, 1)), x.cumsum(dim) }, dim);
  const auto index = torch::arange(length, x.options().dtype(torch::kLong));
  const auto end = (index + size / 2 + 1).clamp_max(length);
  const auto begin = (index - size / 2).clamp_min(0);
  std::vector<int64_t> shape(x.dim(), 1);
  shape[dim] = length;
  return (sums.index_select(dim, end) - sums.index_select(dim, begin)) / (end - begin).to(x.dtype()).view(shape);
}
} // namespace

torch::Tensor
FineUpdateBlockImpl::LocalContrast(const torch::Tensor & images)
{
  // A square's mean, rows then columns: the border's clipped windows are rectangles, so this is exact.
  const auto windowMean = [](const torch::Tensor & x) {
    return WindowMean(WindowMean(x, 2, ContrastWindow), 3, ContrastWindow);
  };
  const auto mean = windowMean(images);
  const auto variance = (windowMean(images * images) - mean * mean).clamp_min(0.0);
  return (images - mean) / (variance + ContrastFloor * ContrastFloor).sqrt();
}

torch::Tensor
FineUpdateBlockImpl::MatchingCosts(const torch::Tensor & fixed, const torch::Tensor & warped)
{
  const int64_t height = fixed.size(2);
  const int64_t width = fixed.size(3);
  constexpr int64_t r = SearchRadius;
  const auto padded = F::pad(warped, F::PadFuncOptions({ r, r, r, r }).mode(torch::kReplicate));
  std::vector<torch::Tensor> costs;
  for (int64_t dy = 0; dy <= 2 * r; ++dy)
  {
    for (int64_t dx = 0; dx <= 2 * r; ++dx)
    {
      const auto shifted = padded.slice(2, dy, dy + height).slice(3, dx, dx + width);
      costs.push_back(F::avg_pool2d((fixed - shifted).pow(2), F::AvgPool2dFuncOptions(BlockSize)));
    }
  }
  return torch::cat(costs, 1);
}

torch::Tensor
FineUpdateBlockImpl::PrepareImages(const torch::Tensor & images)
{
  // Echoes far brighter than the normalisation's upper percentile (wires in water reach 80) gave costs thousands of
  // times those the block was trained on, and corrections of many pixels; and without the local contrast, a
  // recording's faint speckle under bright bone was corrected worse than the training pairs' (Docs/Notebook.md,
  // 2026-12-24).
  return LocalContrast(images.clamp(-1.0, 1.0));
}

std::vector<torch::Tensor>
FineUpdateBlockImpl::forward(const torch::Tensor & fixed, const torch::Tensor & moving, const torch::Tensor & flow,
                             int iterations)
{
  return Update(PrepareImages(fixed), PrepareImages(moving), flow, iterations);
}

std::vector<torch::Tensor>
FineUpdateBlockImpl::Update(const torch::Tensor & preparedFixed, const torch::Tensor & preparedMoving,
                            const torch::Tensor & flow, int iterations)
{
  TORCH_CHECK(preparedFixed.dim() == 4 && preparedFixed.size(1) == 1 &&
                preparedMoving.sizes() == preparedFixed.sizes() && flow.dim() == 4 && flow.size(1) == 2 &&
                flow.size(0) == preparedFixed.size(0) && flow.size(2) == preparedFixed.size(2) &&
                flow.size(3) == preparedFixed.size(3),
              "the fine update needs images (N, 1, H, W) and a flow (N, 2, H, W) of one size");
  Padding padding;
  const auto paddedFixed = PadToMultiple(preparedFixed, BlockSize, padding);
  const auto paddedMoving = PadToMultiple(preparedMoving, BlockSize, padding);
  auto current = PadToMultiple(flow, BlockSize, padding);
  std::vector<torch::Tensor> flows;
  for (int iteration = 0; iteration < iterations; ++iteration)
  {
    const auto warped = WarpImage(paddedMoving, current);
    const auto blocks =
      torch::cat({ F::pixel_unshuffle(torch::cat({ paddedFixed, warped, paddedFixed - warped }, 1), BlockSize),
                   MatchingCosts(paddedFixed, warped) },
                 1);
    current = current + F::pixel_shuffle(m_Layers->forward(blocks), BlockSize);
    flows.push_back(Unpad(current, padding));
  }
  return flows;
}

} // namespace uraft
