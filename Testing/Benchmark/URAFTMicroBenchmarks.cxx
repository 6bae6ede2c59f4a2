// Timings of U-RAFT's parts with Google Benchmark, on 2 threads: encoder, correlation (all-pairs build and lookup
// against the on-demand lookup), one update step, the fine update's parts, and a whole frame of a sequence
// (reference encoded once, warm start from the previous flow) in float32 and in bfloat16; the refinements of the
// filter's field; and a whole sequence registered as the compensation registers it, one frame at a time against
// frames in parallel; the confidence of a field from its forward and swapped registrations, learned against
// forward-backward times texture.
//   URAFTMicroBenchmarks [--benchmark_filter=...]   (untrained weights: timings do not depend on them)

#include "uraftConfidenceEstimator.h"
#include "uraftCorrelationPyramid.h"
#include "uraftFineUpdateBlock.h"
#include "uraftFlowEstimator.h"
#include "uraftOnDemandCorrelation.h"
#include "uraftRAFT.h"
#include "uraftTensorImageBridge.h"
#include "uraftUpdateBlock.h"
#include "uraftFieldRefinement.h"
#include "uraftMotionCompensation.h"
#include "uraftRespiratorySimulation.h"

#include "itkMultiThreaderBase.h"

#include <benchmark/benchmark.h>
#include <opencv2/video/tracking.hpp>

namespace
{

using namespace uraft;

constexpr int Threads = 2;

void
Setup()
{
  SetNumberOfThreads(Threads);
  torch::manual_seed(0);
}

RAFTConfiguration
SmallConfiguration()
{
  return RAFTConfiguration::For(RAFTVariant::Small);
}

/** Feature encoder of U-RAFT small on one image of range(0) x range(0) pixels. */
void
Encoder(benchmark::State & state)
{
  Setup();
  const auto size = state.range(0);
  RAFT network(SmallConfiguration());
  network->eval();
  torch::InferenceMode inference;
  const auto image = torch::randn({ 1, 1, size, size });
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(network->EncodeMoving(image));
  }
}

/** The reference's encoding (feature and context encoders), computed once per sequence. */
void
EncodeReference(benchmark::State & state)
{
  Setup();
  const auto size = state.range(0);
  RAFT network(SmallConfiguration());
  network->eval();
  torch::InferenceMode inference;
  const auto image = torch::randn({ 1, 1, size, size });
  for (auto _ : state)
  {
    auto encoding = network->EncodeFixed(image);
    benchmark::DoNotOptimize(encoding.features);
  }
}

/** All-pairs correlation: building the 4-level volume and one lookup, feature maps for range(0)-pixel frames. */
void
CorrelationAllPairs(benchmark::State & state)
{
  Setup();
  const auto cells = state.range(0) / 8;
  const auto configuration = SmallConfiguration();
  torch::InferenceMode inference;
  const auto fixed = torch::randn({ 1, configuration.featureDimension, cells, cells });
  const auto moving = torch::randn({ 1, configuration.featureDimension, cells, cells });
  const auto coordinates = CoordinateGrid(1, cells, cells, fixed.options()) + torch::randn({ 1, 2, cells, cells });
  for (auto _ : state)
  {
    const CorrelationPyramid pyramid(fixed, moving, configuration.correlationLevels, configuration.correlationRadius);
    benchmark::DoNotOptimize(pyramid.Lookup(coordinates));
  }
}

/** All-pairs lookup alone (the per-iteration cost once the volume exists). */
void
CorrelationAllPairsLookup(benchmark::State & state)
{
  Setup();
  const auto cells = state.range(0) / 8;
  const auto configuration = SmallConfiguration();
  torch::InferenceMode inference;
  const auto fixed = torch::randn({ 1, configuration.featureDimension, cells, cells });
  const auto moving = torch::randn({ 1, configuration.featureDimension, cells, cells });
  const auto coordinates = CoordinateGrid(1, cells, cells, fixed.options()) + torch::randn({ 1, 2, cells, cells });
  const CorrelationPyramid pyramid(fixed, moving, configuration.correlationLevels, configuration.correlationRadius);
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(pyramid.Lookup(coordinates));
  }
}

/** On-demand correlation: pooling the moving features and one lookup (paid at every iteration). */
void
CorrelationOnDemand(benchmark::State & state)
{
  Setup();
  const auto cells = state.range(0) / 8;
  const auto configuration = SmallConfiguration();
  torch::InferenceMode inference;
  const auto fixed = torch::randn({ 1, configuration.featureDimension, cells, cells });
  const auto moving = torch::randn({ 1, configuration.featureDimension, cells, cells });
  const auto coordinates = CoordinateGrid(1, cells, cells, fixed.options()) + torch::randn({ 1, 2, cells, cells });
  for (auto _ : state)
  {
    const OnDemandCorrelation correlation(fixed, moving, configuration.correlationLevels, configuration.correlationRadius);
    benchmark::DoNotOptimize(correlation.Lookup(coordinates));
  }
}

/** One step of the update operator (motion encoder, ConvGRU, flow head) on a range(0)-pixel frame's grid. */
void
UpdateStepSmall(benchmark::State & state)
{
  Setup();
  const auto cells = state.range(0) / 8;
  const auto configuration = SmallConfiguration();
  UpdateBlock block(configuration);
  block->eval();
  torch::InferenceMode inference;
  const auto hidden = torch::tanh(torch::randn({ 1, configuration.hiddenDimension, cells, cells }));
  const auto context = torch::relu(torch::randn({ 1, configuration.contextDimension, cells, cells }));
  const auto correlation = torch::randn({ 1, configuration.CorrelationChannels(), cells, cells });
  const auto flow = torch::randn({ 1, 2, cells, cells });
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(block(hidden, context, correlation, flow));
  }
}

/** Parts of the fine update on range(0) x range(0) pixels: range(1) selects one iteration of the whole block, both
 *  images prepared (0), its matching costs (1), the local contrast of one image (2) or its layers alone (3). */
void
FineUpdate(benchmark::State & state)
{
  Setup();
  const auto size = state.range(0);
  FineUpdateBlock block;
  block->eval();
  torch::InferenceMode inference;
  const auto fixed = torch::randn({ 1, 1, size, size });
  const auto moving = torch::roll(fixed, { 2, 1 }, { 2, 3 });
  const auto flow = torch::randn({ 1, 2, size, size });
  constexpr int64_t cells = FineUpdateBlockImpl::BlockSize * FineUpdateBlockImpl::BlockSize;
  constexpr int64_t side = 2 * FineUpdateBlockImpl::SearchRadius + 1;
  constexpr int64_t offsets = side * side;
  const auto blocks = torch::randn({ 1, 3 * cells + offsets, size / 4, size / 4 });
  const auto layers = block->named_children()["layers"]->as<torch::nn::Sequential>();
  for (auto _ : state)
  {
    switch (state.range(1))
    {
      case 0:
        benchmark::DoNotOptimize(block(fixed, moving, flow, 1));
        break;
      case 1:
        benchmark::DoNotOptimize(FineUpdateBlockImpl::MatchingCosts(fixed, moving));
        break;
      case 2:
        benchmark::DoNotOptimize(FineUpdateBlockImpl::LocalContrast(fixed));
        break;
      default:
        benchmark::DoNotOptimize(layers->forward(blocks));
    }
  }
}

/** Times `estimator` on the frames of a sequence of size x size pixels: the reference encoded once (SetReference),
 *  each frame started from the previous frame's flow (EstimateToReference), one untimed frame first. */
void
TimeWarmStartedFrames(benchmark::State & state, FlowEstimator & estimator, int64_t size)
{
  const auto reference = torch::rand({ size, size }) * 255;
  const auto moving = torch::roll(reference, { 2, 1 }, { 0, 1 });
  estimator.SetReference(reference);
  auto flow = estimator.EstimateToReference(moving);
  for (auto _ : state)
  {
    flow = estimator.EstimateToReference(moving, flow);
    benchmark::DoNotOptimize(flow);
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/** A whole frame of a sequence at range(0) pixels (TimeWarmStartedFrames); range(1) selects the correlation mode,
 *  range(2) the refinement iterations (12: the model default; 1: the pipeline's warm-started frames), range(3) the
 *  precision. */
void
WholeFrame(benchmark::State & state)
{
  Setup();
  const auto mode = static_cast<CorrelationMode>(state.range(1));
  const auto precision = static_cast<InferencePrecision>(state.range(3));
  Model model;
  model.network = RAFT(SmallConfiguration());
  model.metadata.iterations = static_cast<int>(state.range(2));
  FlowEstimator estimator(model);
  estimator.SetCorrelationMode(mode);
  estimator.SetPrecision(precision);
  TimeWarmStartedFrames(state, estimator, state.range(0));
  state.SetLabel(ToString(mode) + ", " + std::to_string(state.range(2)) + " iterations, " + ToString(precision));
}

/** The pipeline's frame at range(0) pixels (TimeWarmStartedFrames): one warm-started iteration, automatic
 *  correlation mode and precision, the network at this scale and with these residual passes. */
void
TimePipelineFrame(benchmark::State & state, double networkScale, int residualPasses)
{
  Setup();
  Model model;
  model.network = RAFT(SmallConfiguration());
  model.metadata.iterations = 1;
  FlowEstimator estimator(model);
  estimator.SetNetworkScale(networkScale);
  estimator.SetResidualPasses(residualPasses);
  TimeWarmStartedFrames(state, estimator, state.range(0));
}

/** The network seeing the images at range(1) percent of their resolution (FlowEstimator::SetNetworkScale; the
 *  pipeline's default is 50 before its refinement, not timed here). */
void
WholeFrameAtNetworkScale(benchmark::State & state)
{
  TimePipelineFrame(state, static_cast<double>(state.range(1)) / 100.0, 0);
}

/** The network alone with range(1) residual passes at twice the resolution (FlowEstimator::SetResidualPasses; the
 *  filter's default without a refinement is 2). */
void
WholeFrameWithResidualPasses(benchmark::State & state)
{
  TimePipelineFrame(state, 1.0, static_cast<int>(state.range(1)));
}

/** The same frame without reuse: both images encoded and no warm start (FlowEstimator::Estimate). */
void
WholeFrameCold(benchmark::State & state)
{
  Setup();
  const auto size = state.range(0);
  Model model;
  model.network = RAFT(SmallConfiguration());
  model.metadata.iterations = 12;
  FlowEstimator estimator(model);
  const auto reference = torch::rand({ size, size }) * 255;
  const auto moving = torch::roll(reference, { 2, 1 }, { 0, 1 });
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(estimator.Estimate(reference, moving));
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/** uraft::RefineFlow (as the filter calls it) on a range(0)-pixel square pair shifted by (2, 1) pixels, from zero
 *  motion, by dense inverse search of preset range(1) down to finest scale range(2) (-1: the preset's). */
void
Refinement(benchmark::State & state)
{
  Setup();
  const auto size = state.range(0);
  auto texture = torch::nn::functional::avg_pool2d(torch::rand({ 1, 1, size + 2, size + 2 }) * 255,
                                                   torch::nn::functional::AvgPool2dFuncOptions(3).stride(1));
  texture = texture.squeeze();
  auto grid = ImageType::New();
  grid->SetRegions(ImageType::SizeType{ { static_cast<unsigned>(size), static_cast<unsigned>(size) } });
  const auto fixed = TensorToImage(texture, grid);
  const auto moving = TensorToImage(torch::roll(texture, { 1, 2 }, { 0, 1 }), grid);
  const auto start = torch::zeros({ 2, size, size });
  FieldRefinementParameters parameters;
  parameters.denseInverseSearch.preset = static_cast<int>(state.range(1));
  parameters.denseInverseSearch.finestScale = static_cast<int>(state.range(2));
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(RefineFlow(fixed, moving, start, parameters));
  }
  state.SetLabel(Describe(parameters));
}

/** A simulated 256 x 256 lung sequence as the main job's, of `frames` frames. */
RespiratorySimulation
SimulatedLung(int64_t frames)
{
  RespiratorySimulationParameters simulation;
  simulation.width = 256;
  simulation.height = 256;
  simulation.spacing = 0.2;
  simulation.numberOfFrames = static_cast<unsigned>(frames);
  simulation.frameRate = 8.0;
  simulation.outOfPlane = 0.2;
  return SimulateRespiratoryUltrasound(simulation);
}

/** uraft::RegisterSequence as RespiratoryMotionCompensation runs it (warm starts with one iteration, the DIS
 *  refinement, bfloat16 where the CPU has it) on SimulatedLung of range(0) frames after the
 *  reference, range(1) frames at once (CompensationParameters::parallelFrames) on the 2 threads. */
void
Sequence(benchmark::State & state)
{
  Setup();
  const auto sequence = SimulatedLung(state.range(0) + 1).sequence;
  Model model;
  model.network = RAFT(SmallConfiguration());
  model.metadata.iterations = 12;
  CompensationParameters parameters;
  parameters.registration.flowEstimator = std::make_shared<FlowEstimator>(model);
  parameters.registration.uraft.threads = Threads;
  parameters.parallelFrames = static_cast<unsigned>(state.range(1));
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(RegisterSequence(sequence, parameters));
  }
  state.SetLabel(std::to_string(state.range(1)) + " frames at once");
  state.counters["frames/s"] =
    benchmark::Counter(static_cast<double>(state.iterations() * state.range(0)), benchmark::Counter::kIsRate);
}

/** The compensation's stages after the registration, on SimulatedLung of range(0) frames with its true
 *  fields: warping every frame onto the reference (uraft::WarpSequence). */
void
Warping(benchmark::State & state)
{
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(Threads);
  const auto simulation = SimulatedLung(state.range(0));
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(WarpSequence(simulation.sequence, simulation.groundTruth));
  }
}

/** The respiratory signal of those fields (uraft::RespiratorySignal, first principal component). */
void
PrincipalComponentSignal(benchmark::State & state)
{
  const auto simulation = SimulatedLung(state.range(0));
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(RespiratorySignal(simulation.groundTruth));
  }
}

/** ConfidenceEstimator::Estimate on a range(0)-pixel square frame, its forward and swapped fields given (their
 *  registrations are a frame's cost each, timed above): range(1) 1 is the learned confidence (the default), 0 the
 *  forward-backward agreement times texture. */
void
Confidence(benchmark::State & state)
{
  Setup();
  const auto size = state.range(0);
  auto grid = ImageType::New();
  grid->SetRegions(ImageType::SizeType{ { static_cast<unsigned>(size), static_cast<unsigned>(size) } });
  const auto fixed = TensorToImage(torch::rand({ size, size }) * 255, grid);
  const auto moving = TensorToImage(torch::rand({ size, size }) * 255, grid);
  const auto forward = torch::randn({ 2, size, size });
  const auto backward = -forward + 0.1 * torch::randn({ 2, size, size });
  const bool learned = state.range(1) == 1;
  const ConfidenceEstimator estimator = learned ? ConfidenceEstimator(ConfidenceNetwork()) : ConfidenceEstimator();
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(estimator.Estimate(fixed, moving, forward, backward));
  }
  state.SetLabel(learned ? "learned" : "forward-backward x texture");
}

} // namespace

BENCHMARK(Encoder)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(EncodeReference)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(CorrelationAllPairs)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(CorrelationAllPairsLookup)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(CorrelationOnDemand)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(UpdateStepSmall)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(FineUpdate)->ArgsProduct({ { 256 }, { 0, 1, 2, 3 } })->Unit(benchmark::kMillisecond);
constexpr auto Float32 = static_cast<int64_t>(InferencePrecision::Float32);
constexpr auto BFloat16 = static_cast<int64_t>(InferencePrecision::BFloat16);
BENCHMARK(WholeFrame)
  ->Args({ 256, static_cast<int64_t>(CorrelationMode::AllPairs), 12, Float32 })
  ->Args({ 256, static_cast<int64_t>(CorrelationMode::OnDemand), 12, Float32 })
  ->Args({ 256, static_cast<int64_t>(CorrelationMode::AllPairs), 1, Float32 })
  ->Args({ 256, static_cast<int64_t>(CorrelationMode::OnDemand), 1, Float32 })
  ->Args({ 256, static_cast<int64_t>(CorrelationMode::OnDemand), 1, BFloat16 })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(WholeFrameAtNetworkScale)
  ->Args({ 256, 100 })
  ->Args({ 256, 75 })
  ->Args({ 256, 50 })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(WholeFrameWithResidualPasses)
  ->Args({ 256, 0 })
  ->Args({ 256, 1 })
  ->Args({ 256, 2 })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(WholeFrameCold)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();
constexpr int64_t Ultrafast = cv::DISOpticalFlow::PRESET_ULTRAFAST;
constexpr int64_t Fast = cv::DISOpticalFlow::PRESET_FAST;
constexpr int64_t Medium = cv::DISOpticalFlow::PRESET_MEDIUM;
BENCHMARK(Refinement)
  ->Args({ 256, Medium, -1 })
  ->Args({ 256, Medium, 0 })
  ->Args({ 256, Fast, -1 })
  ->Args({ 256, Ultrafast, -1 })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

BENCHMARK(Confidence)->Args({ 256, 1 })->Args({ 256, 0 })->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK(Sequence)->Args({ 96, 1 })->Args({ 96, 2 })->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(Warping)->Arg(240)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(PrincipalComponentSignal)->Arg(240)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
