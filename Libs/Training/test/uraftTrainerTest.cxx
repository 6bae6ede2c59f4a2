#include "uraftShiftedTexture.h"
#include "uraftTrainer.h"

#include <gtest/gtest.h>

using namespace uraft;

namespace
{

/** Options of the short runs below: a few steps with three GRU iterations and no noise. */
TrainingOptions
ShortRunOptions()
{
  TrainingOptions options;
  options.steps = 40;
  options.iterations = 3;
  options.warmupFraction = 0.1;
  options.validationInterval = 0;
  options.augmentation.speckleStandardDeviation = 0.0;
  options.augmentation.swapProbability = 0.0;
  return options;
}

/** Runs a fresh small network on one fixed sample and returns `value` of every step's progress. */
std::vector<double>
RunOnOneSample(const TrainingOptions & options, double TrainingProgress::*value)
{
  at::set_num_threads(2);
  torch::manual_seed(4);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  std::mt19937_64 fixedRandom(9);
  const auto sample = ShiftedTexture(fixedRandom);
  Trainer trainer(model, options, [&](std::mt19937_64 &) { return sample; }, { sample });
  std::vector<double> values;
  trainer.Run([&](const TrainingProgress & progress) { values.push_back(progress.*value); });
  return values;
}

/** Expects 40 per-step values, positive at first, whose last `window` average below 0.8 x the first `window`. */
void
ExpectFallsByAFifth(const std::vector<double> & values, size_t window)
{
  ASSERT_EQ(values.size(), 40u);
  double first = 0.0;
  double last = 0.0;
  for (size_t i = 0; i < window; ++i)
  {
    first += values[i] / static_cast<double>(window);
    last += values[values.size() - window + i] / static_cast<double>(window);
  }
  EXPECT_GT(first, 0.0);
  EXPECT_LT(last, 0.8 * first) << "first " << first << " last " << last;
}

} // namespace

TEST(OneCycleLearningRate, RisesThenFalls)
{
  EXPECT_NEAR(OneCycleLearningRate(0, 100, 1.0, 0.1), 1.0 / 25.0, 1e-12);
  EXPECT_NEAR(OneCycleLearningRate(10, 100, 1.0, 0.1), 1.0, 1e-12);
  EXPECT_LT(OneCycleLearningRate(100, 100, 1.0, 0.1), 1e-4);
  EXPECT_GT(OneCycleLearningRate(50, 100, 1.0, 0.1), OneCycleLearningRate(80, 100, 1.0, 0.1));
}

TEST(Trainer, AFewStepsOnATinyCropLowerTheLoss)
{
  ExpectFallsByAFifth(RunOnOneSample(ShortRunOptions(), &TrainingProgress::loss), 3);
}

TEST(RandomSmoothFlow, IsBoundedSmoothAndReproducible)
{
  std::mt19937_64 random(3);
  const auto flow = RandomSmoothFlow(2, 40, 48, 4.0, random);
  ASSERT_EQ(flow.sizes(), (std::vector<int64_t>{ 2, 2, 40, 48 }));
  EXPECT_LE(flow.abs().max().item<double>(), 4.0 + 1e-5);
  EXPECT_GT(flow.abs().max().item<double>(), 0.5);
  // Neighbouring rows differ by at most 2 x amplitude over one lattice spacing, (40 - 1) / 2 rows.
  const double step = 2.0 * 4.0 / 19.5;
  EXPECT_LE((flow.slice(2, 1) - flow.slice(2, 0, -1)).abs().max().item<double>(), step + 1e-4);
  std::mt19937_64 again(3);
  EXPECT_TRUE(torch::equal(flow, RandomSmoothFlow(2, 40, 48, 4.0, again)));
}

TEST(Trainer, LearnsToCorrectPerturbedStarts)
{
  TrainingOptions options = ShortRunOptions();
  options.perturbedStartFraction = 1.0;
  options.perturbedStartAmplitude = 3.0;
  // Half the default peak rate: at the default, random starts can throw a 40-step run on one sample into large
  // flows it does not leave again, depending on the last bits of the BLAS's sums (seen with OpenBLAS).
  options.learningRate = 2e-4;
  ExpectFallsByAFifth(RunOnOneSample(options, &TrainingProgress::loss), 5);
}

TEST(Trainer, FeatureMatchingTeachesTheEncoderToFindTheKnownMatch)
{
  TrainingOptions options = ShortRunOptions();
  options.experimental.featureMatchingWeight = 1.0;
  options.warpPairAmplitude = 8.0;
  ExpectFallsByAFifth(RunOnOneSample(options, &TrainingProgress::featureMatching), 5);
}

TEST(Trainer, WarpFlowTermTeachesTheFlowOfWarpPairsAtEveryScaleAndFromWarmStarts)
{
  TrainingOptions options = ShortRunOptions();
  options.warpFlowWeight = 1.0;
  options.warpPairAmplitude = 4.0;
  options.warpPairMinimumAmplitude = 0.25;
  options.warpPairWarmStartFraction = 0.5;
  options.perturbedStartAmplitude = 2.0;
  ExpectFallsByAFifth(RunOnOneSample(options, &TrainingProgress::warpFlowError), 8);
}

TEST(Trainer, KnownFlowTermTeachesTheFlowOfLabelledBatchesAndOnlyOfThem)
{
  TrainingOptions options = ShortRunOptions();
  options.knownFlowWeight = 1.0;
  ExpectFallsByAFifth(RunOnOneSample(options, &TrainingProgress::warpFlowError), 5);

  torch::manual_seed(4);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  std::mt19937_64 random(9);
  TrainingSample unlabelled = ShiftedTexture(random);
  unlabelled.trueFlow = torch::Tensor();
  options.steps = 1;
  Trainer trainer(model, options, [&](std::mt19937_64 &) { return unlabelled; }, {});
  EXPECT_EQ(trainer.Step(unlabelled).warpFlowError, 0.0); // nothing to learn the flow from
}

TEST(Trainer, ResumesFromItsCheckpoint)
{
  at::set_num_threads(2);
  const auto folder = std::filesystem::temp_directory_path() / ("uraft-trainer-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  auto makeTrainer = [&](int64_t steps) {
    torch::manual_seed(4);
    Model model;
    model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
    TrainingOptions options;
    options.steps = steps;
    options.iterations = 2;
    options.validationInterval = 2;
    options.checkpointInterval = 2;
    options.checkpointDirectory = folder;
    options.logFile = folder / "log.csv";
    options.loss.cyclic = false;
    std::mt19937_64 random(1);
    auto validation = ShiftedTexture(random);
    return std::make_unique<Trainer>(model, options, ShiftedTexture, std::vector<TrainingSample>{ validation });
  };
  makeTrainer(2)->Run();
  // A run killed after its checkpoint logged a step that the resumed run repeats.
  std::ofstream(folder / "log.csv", std::ios::app) << "3,0.5,0.5,0.1,0.0001,,1\n";
  auto resumed = makeTrainer(4);
  ASSERT_TRUE(resumed->Resume());
  EXPECT_EQ(resumed->CompletedSteps(), 2);
  resumed->Run();
  EXPECT_EQ(resumed->CompletedSteps(), 4);
  std::ifstream log(folder / "log.csv");
  std::string line;
  int lines = 0;
  while (std::getline(log, line))
  {
    ++lines;
  }
  EXPECT_EQ(lines, 5); // header and four steps, step 3 once
  EXPECT_GE(resumed->Validate(), 0.0);
}

TEST(Trainer, TrainsOnACUDADeviceWhereThereIsOneAndSavesAModelEveryBuildReads)
{
  if (!torch::cuda::is_available())
  {
    GTEST_SKIP() << "no CUDA device here (LibTorch " << TORCH_VERSION << ")";
  }
  torch::manual_seed(4);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  auto options = ShortRunOptions();
  options.steps = 3;
  options.device = torch::Device(torch::kCUDA, 0);
  options.warpFlowWeight = 1.0;
  options.perturbedStartFraction = 0.5;
  std::mt19937_64 random(9);
  const auto sample = ShiftedTexture(random);
  Trainer trainer(model, options, [&](std::mt19937_64 &) { return sample; }, { sample });
  trainer.Run();
  EXPECT_TRUE(trainer.GetModel().network->parameters().front().is_cuda());
  EXPECT_GE(trainer.Validate(), 0.0);

  const auto path = std::filesystem::temp_directory_path() / ("uraft-cuda-model-" + std::to_string(::getpid()) + ".pt");
  SaveModel(trainer.GetModel(), path);
  const auto loaded = LoadModel(path);
  std::filesystem::remove(path);
  EXPECT_TRUE(loaded.network->parameters().front().device().is_cpu());
  EXPECT_TRUE(torch::allclose(loaded.network->parameters().front(),
                              trainer.GetModel().network->parameters().front().cpu()));
}
