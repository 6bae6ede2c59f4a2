#include "uraftModelDiagnostics.h"

#include "uraftImagePreprocessing.h"
#include "uraftRAFT.h"

#include <stdexcept>

namespace uraft
{

namespace
{

namespace F = torch::nn::functional;

double
MeanEndPointError(const torch::Tensor & flow, const torch::Tensor & truth)
{
  return (flow - truth).pow(2).sum(1).sqrt().mean().item<double>();
}

/** (cells, 2) x, y positions of the cells of an h x w feature map, row by row. */
torch::Tensor
CellPositions(int64_t height, int64_t width)
{
  auto x = torch::arange(width, torch::kFloat).repeat({ height });
  auto y = torch::arange(height, torch::kFloat).repeat_interleave(width);
  return torch::stack({ x, y }, 1);
}

} // namespace

CorrelationMeasures
MeasureCorrelation(const torch::Tensor & fixedFeatures, const torch::Tensor & movingFeatures,
                   const torch::Tensor & trueFlow, int radius)
{
  // Correlation of the feature maps, (fixed cells, moving cells), as the network's all-pairs volume.
  const auto dimension = fixedFeatures.size(1);
  const auto height = fixedFeatures.size(2);
  const auto width = fixedFeatures.size(3);
  const auto fixedCells = fixedFeatures.reshape({ dimension, height * width }).t();
  const auto correlation = torch::matmul(fixedCells, movingFeatures.reshape({ dimension, height * width }));
  const auto positions = CellPositions(height, width);
  const auto offsets = (positions.unsqueeze(1) - positions.unsqueeze(0)).abs();
  const auto outsideLookup = std::get<0>(offsets.max(2)) > radius;
  const auto peaks = positions.index_select(0, correlation.masked_fill(outsideLookup, -INFINITY).argmax(1));
  const auto trueFlowCells = F::avg_pool2d(trueFlow, F::AvgPool2dFuncOptions(8)).reshape({ 2, -1 }).t() / 8.0;
  const auto trueMatches = positions + trueFlowCells;
  const auto selfCorrelation = torch::matmul(fixedCells, fixedCells.t());
  const double cells = static_cast<double>(height * width);

  CorrelationMeasures measures;
  measures.peakDistance = (peaks - trueMatches).pow(2).sum(1).sqrt().sum().item<double>() / cells;
  measures.zeroMotionDistance = trueFlowCells.pow(2).sum(1).sqrt().sum().item<double>() / cells;
  measures.selfMatchFraction = selfCorrelation.argmax(1).eq(torch::arange(height * width)).sum().item<double>() / cells;
  return measures;
}

ModelDiagnostics
DiagnoseModel(Model & model, const std::vector<TrainingSample> & samples, const std::vector<int> & iterations)
{
  if (samples.empty())
  {
    throw std::invalid_argument("DiagnoseModel: no samples");
  }
  torch::NoGradGuard noGrad;
  const bool training = model.network->is_training();
  model.network->eval();
  const int modelIterations = model.metadata.iterations;
  const int radius = model.network->Configuration().correlationRadius;

  ModelDiagnostics result;
  std::vector<double> byIterations(iterations.size(), 0.0);
  double cells = 0.0;
  for (const auto & sample : samples)
  {
    if (!sample.trueFlow.defined() || sample.fixed.size(0) != 1)
    {
      throw std::invalid_argument("DiagnoseModel: samples must be single labelled pairs");
    }
    const auto fixed = NormalizeIntensity(sample.fixed, model.metadata.normalization);
    const auto moving = NormalizeIntensity(sample.moving, model.metadata.normalization);
    const auto encoding = model.network->EncodeFixed(fixed);
    const auto movingFeatures = model.network->EncodeMoving(moving);
    for (size_t i = 0; i < iterations.size(); ++i)
    {
      const auto flow = model.network->Refine(encoding, movingFeatures, iterations[i], {}, false).flows.back();
      byIterations[i] += MeanEndPointError(flow, sample.trueFlow);
    }
    const auto fromTruth =
      model.network->Refine(encoding, movingFeatures, modelIterations, sample.trueFlow, false).flows.back();
    result.endPointErrorFromTruth += MeanEndPointError(fromTruth, sample.trueFlow);

    const auto measures = MeasureCorrelation(encoding.features, movingFeatures, sample.trueFlow, radius);
    const double sampleCells = static_cast<double>(encoding.features.size(2) * encoding.features.size(3));
    result.correlationPeakDistance += measures.peakDistance * sampleCells;
    result.zeroMotionDistance += measures.zeroMotionDistance * sampleCells;
    result.selfMatchFraction += measures.selfMatchFraction * sampleCells;
    cells += sampleCells;
  }
  model.network->train(training);

  const double count = static_cast<double>(samples.size());
  for (size_t i = 0; i < iterations.size(); ++i)
  {
    result.endPointErrorByIterations.emplace_back(iterations[i], byIterations[i] / count);
  }
  result.endPointErrorFromTruth /= count;
  result.correlationPeakDistance /= cells;
  result.zeroMotionDistance /= cells;
  result.selfMatchFraction /= cells;
  return result;
}

} // namespace uraft
