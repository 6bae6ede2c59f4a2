#include "uraftRAFT.h"

#include "uraftCorrelationPyramid.h"

#include <optional>

namespace uraft
{

namespace F = torch::nn::functional;

RAFTImpl::RAFTImpl(const RAFTConfiguration & configuration)
  : m_Configuration(configuration)
{
  const bool small = configuration.variant == RAFTVariant::Small;
  m_FeatureEncoder = register_module(
    "fnet",
    FeatureEncoder(configuration.variant, configuration.inputChannels, configuration.featureDimension, NormalizationLayer::Instance));
  m_ContextEncoder = register_module("cnet",
                                     FeatureEncoder(configuration.variant,
                                                    configuration.inputChannels,
                                                    configuration.hiddenDimension + configuration.contextDimension,
                                                    small ? NormalizationLayer::None : NormalizationLayer::Batch));
  m_UpdateBlock = register_module("update_block", UpdateBlock(configuration));
}

FixedImageEncoding
RAFTImpl::EncodeFixed(const torch::Tensor & fixed)
{
  FixedImageEncoding encoding;
  encoding.features = m_FeatureEncoder(fixed);
  auto context = m_ContextEncoder(fixed).split_with_sizes(
    { m_Configuration.hiddenDimension, m_Configuration.contextDimension }, 1);
  encoding.hidden = torch::tanh(context[0]);
  encoding.context = torch::relu(context[1]);
  return encoding;
}

torch::Tensor
RAFTImpl::EncodeMoving(const torch::Tensor & moving)
{
  return m_FeatureEncoder(moving);
}

RAFTPrediction
RAFTImpl::forward(const torch::Tensor & fixed,
                  const torch::Tensor & moving,
                  int iterations,
                  const torch::Tensor & initialFlow,
                  bool keepAllIterations)
{
  TORCH_CHECK(fixed.dim() == 4 && fixed.sizes() == moving.sizes(), "fixed and moving must be (N, C, H, W) of one size");
  TORCH_CHECK(fixed.size(2) % 8 == 0 && fixed.size(3) % 8 == 0, "image height and width must be multiples of 8");
  return Refine(EncodeFixed(fixed), EncodeMoving(moving), iterations, initialFlow, keepAllIterations);
}

RAFTPrediction
RAFTImpl::Refine(const FixedImageEncoding & fixed,
                 const torch::Tensor & movingFeatures,
                 int iterations,
                 const torch::Tensor & initialFlow,
                 bool keepAllIterations)
{
  TORCH_CHECK(iterations > 0, "at least one refinement iteration is needed");
  const auto batch = fixed.features.size(0);
  const auto height = fixed.features.size(2);
  const auto width = fixed.features.size(3);
  std::optional<CorrelationPyramid> allPairs;
  std::optional<OnDemandCorrelation> onDemand;
  if (UsesOnDemandCorrelation(m_CorrelationMode, height, width, iterations))
  {
    onDemand.emplace(fixed.features, movingFeatures, m_Configuration.correlationLevels, m_Configuration.correlationRadius);
  }
  else
  {
    allPairs.emplace(fixed.features, movingFeatures, m_Configuration.correlationLevels, m_Configuration.correlationRadius);
  }
  const auto origin = CoordinateGrid(batch, height, width, fixed.features.options());
  auto flow = initialFlow.defined() ? DownsampleFlow(initialFlow) : torch::zeros_like(origin);
  auto hidden = fixed.hidden;

  RAFTPrediction prediction;
  for (int iteration = 0; iteration < iterations; ++iteration)
  {
    // As in RAFT, gradients do not flow through the lookup coordinates.
    flow = flow.detach();
    const auto coordinates = origin + flow;
    auto lookup = onDemand ? onDemand->Lookup(coordinates) : allPairs->Lookup(coordinates);
    auto step = m_UpdateBlock(hidden, fixed.context, lookup, flow);
    hidden = step.hidden;
    flow = flow + step.flowDelta;
    ++prediction.iterationsRun;
    if (keepAllIterations || iteration + 1 == iterations)
    {
      prediction.flows.push_back(Upsample(flow, step.upsampleMask));
    }
  }
  prediction.lowResolutionFlow = flow;
  return prediction;
}

torch::Tensor
RAFTImpl::Upsample(const torch::Tensor & flow, const torch::Tensor & mask) const
{
  const auto n = flow.size(0);
  const auto h = flow.size(2);
  const auto w = flow.size(3);
  if (!mask.defined())
  {
    return 8.0 * F::interpolate(flow,
                                F::InterpolateFuncOptions()
                                  .size(std::vector<int64_t>{ 8 * h, 8 * w })
                                  .mode(torch::kBilinear)
                                  .align_corners(true));
  }
  // Convex combination of the 3x3 coarse neighbours with learned weights (RAFT full).
  auto weights = torch::softmax(mask.view({ n, 1, 9, 8, 8, h, w }), 2);
  auto neighbours = F::unfold(8.0 * flow, F::UnfoldFuncOptions({ 3, 3 }).padding(1)).view({ n, 2, 9, 1, 1, h, w });
  auto upsampled = torch::sum(weights * neighbours, 2); // (n, 2, 8, 8, h, w)
  return upsampled.permute({ 0, 1, 4, 2, 5, 3 }).reshape({ n, 2, 8 * h, 8 * w });
}

int64_t
RAFTImpl::NumberOfParameters() const
{
  int64_t count = 0;
  for (const auto & parameter : parameters())
  {
    count += parameter.numel();
  }
  return count;
}

torch::Tensor
DownsampleFlow(const torch::Tensor & flow)
{
  return F::avg_pool2d(flow, F::AvgPool2dFuncOptions(8).stride(8)) / 8.0;
}

} // namespace uraft
