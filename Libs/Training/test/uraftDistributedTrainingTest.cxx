#include "uraftDistributedTraining.h"
#include "uraftLoopbackRun.h"
#include "uraftShiftedTexture.h"
#include "uraftTrainer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>

#include <unistd.h>

using namespace uraft;

namespace
{

/** Deterministic options: no augmentation or random starts, so that a batch's gradient depends on its pairs only. */
TrainingOptions
DeterministicOptions(int64_t steps)
{
  TrainingOptions options;
  options.steps = steps;
  options.iterations = 2;
  options.validationInterval = 0;
  options.checkpointInterval = 0;
  options.loss.cyclic = false;
  options.augmentation.flipProbability = 0.0;
  options.augmentation.swapProbability = 0.0;
  options.augmentation.gainRange = 0.0;
  options.augmentation.gammaRange = 0.0;
  options.augmentation.speckleStandardDeviation = 0.0;
  return options;
}

Model
FreshModel()
{
  torch::manual_seed(4);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  return model;
}

/** ||a - b|| / ||b|| over all parameters. */
double
RelativeDifference(const Model & a, const Model & b)
{
  double difference = 0.0;
  double norm = 0.0;
  const auto left = a.network->parameters();
  const auto right = b.network->parameters();
  for (size_t i = 0; i < left.size(); ++i)
  {
    difference += (left[i] - right[i]).pow(2).sum().item<double>();
    norm += right[i].pow(2).sum().item<double>();
  }
  return std::sqrt(difference / norm);
}

#define SKIP_WITHOUT_GLOO()                                                                                            \
  if (!HasDistributedTraining())                                                                                       \
  {                                                                                                                    \
    GTEST_SKIP() << "this build has no c10d Gloo process group (libgloo-dev)";                                         \
  }

} // namespace

TEST(DistributedSettings, ReadsTheTorchrunVariablesAndRejectsMalformedOnes)
{
  ::setenv("MASTER_ADDR", "10.0.0.7", 1);
  ::setenv("MASTER_PORT", "29611", 1);
  ::setenv("WORLD_SIZE", "4", 1);
  ::setenv("RANK", "3", 1);
  ::setenv("LOCAL_RANK", "1", 1);
  const auto settings = DistributedSettingsFromEnvironment();
  EXPECT_EQ(settings.masterAddress, "10.0.0.7");
  EXPECT_EQ(settings.masterPort, 29611);
  EXPECT_EQ(settings.worldSize, 4);
  EXPECT_EQ(settings.rank, 3);
  EXPECT_EQ(settings.localRank, 1);
  EXPECT_TRUE(settings.IsDistributed());
  EXPECT_NO_THROW(CheckDistributedSettings(settings));
  ::setenv("RANK", "three", 1);
  EXPECT_THROW(DistributedSettingsFromEnvironment(), std::invalid_argument);
  for (const char * name : { "MASTER_ADDR", "MASTER_PORT", "WORLD_SIZE", "RANK", "LOCAL_RANK" })
  {
    ::unsetenv(name);
  }
  const auto single = DistributedSettingsFromEnvironment();
  EXPECT_FALSE(single.IsDistributed());
  EXPECT_EQ(single.rank, 0);
  DistributedSettings outside;
  outside.worldSize = 2;
  outside.rank = 2;
  EXPECT_THROW(CheckDistributedSettings(outside), std::invalid_argument);
}

TEST(DistributedSettings, RankZeroKeepsTheSeedAndOthersGetTheirOwn)
{
  EXPECT_EQ(RankSeed(17, 0), 17u);
  EXPECT_NE(RankSeed(17, 1), 17u);
  EXPECT_NE(RankSeed(17, 1), RankSeed(17, 2));
  EXPECT_EQ(RankSeed(17, 1), RankSeed(17, 1));
}

TEST(DataParallelTrainer, TwoRanksEndWhereOneProcessWithTheirCombinedBatchEnds)
{
  SKIP_WITHOUT_GLOO();
  at::set_num_threads(1);
  constexpr int64_t steps = 3;
  std::mt19937_64 random(5);
  const TrainingSample shards[2] = { ShiftedTexture(random), ShiftedTexture(random) };
  const auto combined = ConcatenateSamples({ shards[0], shards[1] });

  const Model initial = FreshModel();
  Trainer single(CloneModel(initial), DeterministicOptions(steps), [&](std::mt19937_64 &) { return combined; }, {});
  single.Run();

  const int port = FreeLoopbackPort();
  std::vector<Model> ranks = { CloneModel(initial), CloneModel(initial) };
  // Rank 1 starts from other weights: joining the run must replace them with rank 0's.
  torch::manual_seed(99);
  ranks[1] = FreshModel();
  for (auto & parameter : ranks[1].network->parameters())
  {
    torch::NoGradGuard noGrad;
    parameter.add_(0.01);
  }
  auto runRank = [&](int rank) {
    Trainer trainer(ranks[rank], DeterministicOptions(steps), [&, rank](std::mt19937_64 &) { return shards[rank]; }, {});
    trainer.SetCommunicator(JoinProcessGroup(LoopbackRun(port, 2, rank)));
    trainer.Run();
    return trainer.GetModel();
  };
  auto second = std::async(std::launch::async, runRank, 1);
  const Model first = runRank(0);
  const Model other = second.get();

  EXPECT_LE(RelativeDifference(first, single.GetModel()), 1e-5);
  EXPECT_LE(RelativeDifference(other, single.GetModel()), 1e-5);
  EXPECT_GT(RelativeDifference(initial, single.GetModel()), 1e-4) << "the run must have changed the weights";
}

TEST(DataParallelTrainer, AResumedRunContinuesItsScheduleWithAnotherWorldSize)
{
  SKIP_WITHOUT_GLOO();
  at::set_num_threads(1);
  const auto folder = std::filesystem::temp_directory_path() / ("uraft-distributed-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  auto options = DeterministicOptions(6);
  options.checkpointInterval = 3;
  options.checkpointDirectory = folder;
  options.logFile = folder / "log.csv";
  std::mt19937_64 random(5);
  const auto sample = ShiftedTexture(random);
  const Model initial = FreshModel();

  // Two ranks, stopped right after the checkpoint of step 3 as a killed run is.
  struct Stop
  {
  };
  const int port = FreeLoopbackPort();
  auto runRank = [&](int rank) {
    Trainer trainer(CloneModel(initial), options, [&](std::mt19937_64 &) { return sample; }, {});
    trainer.SetCommunicator(JoinProcessGroup(LoopbackRun(port, 2, rank)));
    try
    {
      trainer.Run([](const TrainingProgress & progress) {
        if (progress.step == 3)
        {
          throw Stop{};
        }
      });
    }
    catch (const Stop &)
    {
    }
    return trainer.CompletedSteps();
  };
  auto second = std::async(std::launch::async, runRank, 1);
  EXPECT_EQ(runRank(0), 3);
  EXPECT_EQ(second.get(), 3);
  ASSERT_TRUE(std::filesystem::exists(folder / "state.txt"));

  // One process resumes it.
  Trainer resumed(CloneModel(initial), options, [&](std::mt19937_64 &) { return sample; }, {});
  ASSERT_TRUE(resumed.Resume());
  EXPECT_EQ(resumed.CompletedSteps(), 3);
  std::vector<TrainingProgress> progress;
  resumed.Run([&](const TrainingProgress & step) { progress.push_back(step); });
  ASSERT_EQ(progress.size(), 3u);
  for (const auto & step : progress)
  {
    EXPECT_DOUBLE_EQ(step.learningRate,
                     OneCycleLearningRate(step.step - 1, options.steps, options.learningRate, options.warmupFraction));
  }
  std::ifstream log(folder / "log.csv");
  int lines = 0;
  for (std::string line; std::getline(log, line);)
  {
    ++lines;
  }
  EXPECT_EQ(lines, 7) << "the header and steps 1 to 6, each once";
  std::filesystem::remove_all(folder);
}

TEST(DataParallelTrainer, AMissingPeerStopsTheRunWithAClearErrorWithinTheTimeout)
{
  SKIP_WITHOUT_GLOO();
  const auto start = std::chrono::steady_clock::now();
  try
  {
    JoinProcessGroup(LoopbackRun(FreeLoopbackPort(), 2, 0, 2));
    FAIL() << "joined a run whose second rank never came";
  }
  catch (const std::runtime_error & error)
  {
    const std::string message = error.what();
    EXPECT_NE(message.find("could not join the run"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST(DataParallelTrainer, ARankThatDiesMidRunStopsTheOthersWithinTheTimeout)
{
  SKIP_WITHOUT_GLOO();
  at::set_num_threads(1);
  std::mt19937_64 random(5);
  const auto sample = ShiftedTexture(random);
  const Model initial = FreshModel();
  const int port = FreeLoopbackPort();
  // Rank 1 joins, takes one step and leaves; rank 0 must not wait for it past the timeout.
  auto quitter = std::async(std::launch::async, [&] {
    Trainer trainer(CloneModel(initial), DeterministicOptions(1), [&](std::mt19937_64 &) { return sample; }, {});
    trainer.SetCommunicator(JoinProcessGroup(LoopbackRun(port, 2, 1, 3)));
    trainer.Run();
  });
  Trainer trainer(CloneModel(initial), DeterministicOptions(20), [&](std::mt19937_64 &) { return sample; }, {});
  trainer.SetCommunicator(JoinProcessGroup(LoopbackRun(port, 2, 0, 3)));
  const auto start = std::chrono::steady_clock::now();
  try
  {
    trainer.Run();
    FAIL() << "trained on after its peer left";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("distributed training"), std::string::npos) << error.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  EXPECT_EQ(trainer.CompletedSteps(), 1);
  quitter.get();
}
