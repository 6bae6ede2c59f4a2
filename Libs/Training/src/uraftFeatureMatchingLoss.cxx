#include "uraftFeatureMatchingLoss.h"

#include "uraftCorrelationPyramid.h"
#include "uraftRAFT.h"

namespace uraft
{

namespace F = torch::nn::functional;

torch::Tensor
FeatureMatchingLoss(const torch::Tensor & fixedFeatures, const torch::Tensor & movingFeatures, const torch::Tensor & flow)
{
  TORCH_CHECK(fixedFeatures.dim() == 4 && fixedFeatures.sizes() == movingFeatures.sizes(),
              "fixed and moving features must be (N, D, h, w) of one size");
  const auto batch = fixedFeatures.size(0);
  const auto height = fixedFeatures.size(2);
  const auto width = fixedFeatures.size(3);
  TORCH_CHECK(flow.dim() == 4 && flow.size(0) == batch && flow.size(1) == 2 && flow.size(2) == 8 * height &&
                flow.size(3) == 8 * width,
              "the flow must be (N, 2, 8h, 8w) for features (N, D, h, w)");
  const auto cells = height * width;

  // (N, fixed cells, moving cells) as RAFT's correlation volume, then log-probabilities over the moving cells.
  const auto correlation = AllPairsCorrelation(fixedFeatures, movingFeatures);
  const auto logProbability = F::log_softmax(correlation, 2).reshape({ batch * cells, 1, height, width });

  // Bilinear sampling of the log-probabilities at the true match is the cross-entropy with a bilinear target.
  const auto matches = (CoordinateGrid(batch, height, width, flow.options()) + DownsampleFlow(flow))
                         .permute({ 0, 2, 3, 1 })
                         .reshape({ batch * cells, 1, 1, 2 });
  const auto x = matches.select(3, 0);
  const auto y = matches.select(3, 1);
  const auto inside = (x >= 0) & (x <= width - 1) & (y >= 0) & (y <= height - 1);
  const auto logLikelihood = BilinearSample(logProbability, matches).reshape_as(inside);
  const auto counted = inside.to(logLikelihood.dtype());
  return -(logLikelihood * counted).sum() / counted.sum().clamp_min(1.0);
}

} // namespace uraft
