// Data-parallel training throughput with Google Benchmark: one optimisation step of the small network (batch 4 of
// 128 x 128 pairs per rank, 4 GRU iterations, the warp-pair term of the recipe) by 1 rank on 2 threads against 2
// ranks on 1 thread each, in one process over 127.0.0.1; and the gradient all-reduce alone, one bucket the size of
// the small network's parameters. On two cores the second rank adds no compute: the ratio shows the overhead.
//   URAFTTrainingBenchmarks [--benchmark_filter=...]   (untrained weights: timings do not depend on them)

#include "uraftDistributedTraining.h"
#include "uraftLoopbackRun.h"
#include "uraftSpatialTransformer.h"
#include "uraftTrainer.h"

#include <benchmark/benchmark.h>

#include <future>

namespace
{

using namespace uraft;

constexpr int CoresUsed = 2;
constexpr int64_t Crop = 128;
constexpr int Batch = 4;

/** A batch of textured pairs, the moving image shifted: what a step costs does not depend on the content. */
TrainingSample
TexturedBatch()
{
  auto texture = torch::nn::functional::avg_pool2d(torch::rand({ Batch, 1, Crop + 8, Crop + 8 }) * 255,
                                                   torch::nn::functional::AvgPool2dFuncOptions(3).stride(1));
  auto moving = texture.slice(2, 0, Crop).slice(3, 0, Crop).contiguous();
  auto flow = torch::full({ Batch, 2, Crop, Crop }, 1.5);
  return { WarpImage(moving, flow), moving, {} };
}

TrainingOptions
RecipeOptions()
{
  TrainingOptions options;
  options.steps = 1000000;
  options.iterations = 4;
  options.loss.cyclic = false;
  options.warpFlowWeight = 1.0;
  options.validationInterval = 0;
  options.checkpointInterval = 0;
  return options;
}

/** `ranks` communicators of one run on this machine. */
std::vector<std::shared_ptr<ProcessGroupCommunicator>>
JoinLocally(int ranks)
{
  const int port = FreeLoopbackPort();
  std::vector<std::future<std::shared_ptr<ProcessGroupCommunicator>>> joining;
  for (int rank = 0; rank < ranks; ++rank)
  {
    joining.push_back(std::async(std::launch::async, [=] { return JoinProcessGroup(LoopbackRun(port, ranks, rank, 300)); }));
  }
  std::vector<std::shared_ptr<ProcessGroupCommunicator>> communicators;
  for (auto & join : joining)
  {
    communicators.push_back(join.get());
  }
  return communicators;
}

void
DataParallelTrainingStep(benchmark::State & state)
{
  const int ranks = static_cast<int>(state.range(0));
  at::set_num_threads(CoresUsed / ranks);
  torch::manual_seed(0);
  const auto batch = TexturedBatch();
  std::vector<std::unique_ptr<Trainer>> trainers;
  for (int rank = 0; rank < ranks; ++rank)
  {
    Model model;
    model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
    trainers.push_back(std::make_unique<Trainer>(model, RecipeOptions(), [&](std::mt19937_64 &) { return batch; },
                                                 std::vector<TrainingSample>{}));
  }
  if (ranks > 1)
  {
    const auto communicators = JoinLocally(ranks);
    // Joining is collective (rank 0's weights go to the others): every rank at once.
    std::vector<std::future<void>> joining;
    for (int rank = 0; rank < ranks; ++rank)
    {
      joining.push_back(std::async(std::launch::async, [&, rank] { trainers[rank]->SetCommunicator(communicators[rank]); }));
    }
    for (auto & join : joining)
    {
      join.get();
    }
  }
  for (auto _ : state)
  {
    std::vector<std::future<void>> others;
    for (int rank = 1; rank < ranks; ++rank)
    {
      others.push_back(std::async(std::launch::async, [&, rank] { trainers[rank]->Step(batch); }));
    }
    trainers[0]->Step(batch);
    for (auto & other : others)
    {
      other.get();
    }
  }
  state.SetItemsProcessed(state.iterations() * ranks * Batch); // samples
  state.counters["threads_per_rank"] = CoresUsed / ranks;
}

void
GradientAllReduce(benchmark::State & state)
{
  const int ranks = static_cast<int>(state.range(0));
  at::set_num_threads(1);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  int64_t elements = 0;
  for (const auto & parameter : model.network->parameters())
  {
    elements += parameter.numel();
  }
  std::vector<std::vector<torch::Tensor>> parameters(static_cast<size_t>(ranks));
  for (auto & rankParameters : parameters)
  {
    auto parameter = torch::zeros({ elements }, torch::requires_grad());
    parameter.mutable_grad() = torch::rand({ elements });
    rankParameters.push_back(parameter);
  }
  const auto communicators = JoinLocally(ranks);
  for (auto _ : state)
  {
    std::vector<std::future<void>> others;
    for (int rank = 1; rank < ranks; ++rank)
    {
      others.push_back(std::async(std::launch::async, [&, rank] { communicators[rank]->AverageGradients(parameters[rank]); }));
    }
    communicators[0]->AverageGradients(parameters[0]);
    for (auto & other : others)
    {
      other.get();
    }
  }
  state.SetBytesProcessed(state.iterations() * elements * static_cast<int64_t>(sizeof(float)));
  state.counters["parameters"] = static_cast<double>(elements);
}

} // namespace

BENCHMARK(DataParallelTrainingStep)->ArgName("ranks")->Arg(1)->Arg(2)->Iterations(6)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(GradientAllReduce)->ArgName("ranks")->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
