#include "uraftSequenceAdaptation.h"

#include "uraftFlowEstimator.h"
#include "uraftImagePreprocessing.h"
#include "uraftRespiratorySimulation.h"
#include "uraftTensorImageBridge.h"
#include "uraftTrainingData.h"
#include "uraftUnsupervisedLoss.h"

#include <gtest/gtest.h>

#include <iostream>
#include <stdexcept>

using namespace uraft;

namespace
{

ImageSequence Breathing()
{
  RespiratorySimulationParameters p;
  p.width = 64;
  p.height = 64;
  p.spacing = 0.45;
  p.numberOfFrames = 6;
  p.frameRate = 4.0;
  p.seed = 3;
  return SimulateRespiratoryUltrasound(p).sequence;
}

Model SmallNetwork()
{
  torch::manual_seed(0);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  model.metadata.iterations = 4;
  return model;
}

/** Largest absolute difference between the parameters of two modules of one architecture. */
double Difference(const torch::nn::Module & a, const torch::nn::Module & b)
{
  const auto parameters = b.named_parameters();
  double largest = 0.0;
  for (const auto & parameter : a.named_parameters())
  {
    largest = std::max(largest, (parameter.value() - parameters[parameter.key()]).abs().max().item<double>());
  }
  return largest;
}

/** Largest absolute difference between the two models' network parameters. */
double Difference(const Model & a, const Model & b)
{
  return Difference(*a.network, *b.network);
}

/** The unsupervised loss (1 - MS-SSIM plus smoothness) of `model` over the sequence's consecutive whole frames. */
double TargetLoss(Model model, const ImageSequence & sequence)
{
  torch::NoGradGuard noGrad;
  model.network->eval();
  double total = 0.0;
  for (size_t i = 0; i + 1 < sequence.frames.size(); ++i)
  {
    const auto fixed = NormalizeIntensity(ImageToTensor(sequence.frames[i]).unsqueeze(0).unsqueeze(0));
    const auto moving = NormalizeIntensity(ImageToTensor(sequence.frames[i + 1]).unsqueeze(0).unsqueeze(0));
    const auto flows = model.network->forward(fixed, moving, model.metadata.iterations, {}, false).flows;
    total += DirectionalLoss({ flows.back() }, fixed, moving, UnsupervisedLossOptions{}).total.item<double>();
  }
  return total / static_cast<double>(sequence.frames.size() - 1);
}

/** Eight known-motion pairs of the sequence (64 px) from a generator of their own, not the adaptation's seed. */
std::vector<TrainingSample> NewKnownMotionPairs(const ImageSequence & sequence)
{
  KnownMotionPairOptions known;
  known.size = 64;
  const SampleSource pairs = MakeKnownMotionPairSource({ sequence }, known);
  std::mt19937_64 random(12345);
  std::vector<TrainingSample> drawn;
  for (int i = 0; i < 8; ++i)
  {
    drawn.push_back(pairs(random));
  }
  return drawn;
}

/** The network's mean end-point error (px) at its own iterations on known-motion pairs of the sequence that the
 *  adaptation never drew. */
double NetworkErrorOnNewPairs(Model model, const ImageSequence & sequence)
{
  torch::NoGradGuard noGrad;
  model.network->eval();
  const std::vector<TrainingSample> pairs = NewKnownMotionPairs(sequence);
  double total = 0.0;
  for (const TrainingSample & pair : pairs)
  {
    const auto flow = model.network
                        ->forward(NormalizeIntensity(pair.fixed), NormalizeIntensity(pair.moving),
                                  model.metadata.iterations, {}, false)
                        .flows.back();
    total += (flow - pair.trueFlow).norm(2, 1).mean().item<double>();
  }
  return total / static_cast<double>(pairs.size());
}

/** The fine update's mean error (px) on known-motion pairs of the sequence that the adaptation never drew. */
double FineUpdateErrorOnNewPairs(const Model & model, const ImageSequence & sequence)
{
  FlowEstimator network(model);
  std::vector<FineUpdatePool> registered;
  for (const TrainingSample & pair : NewKnownMotionPairs(sequence))
  {
    registered.push_back(RegisterForFineUpdate(network, pair));
  }
  FineUpdateBlock block = model.fineUpdate;
  return FineUpdateError(block, ConcatenateFineUpdatePools(registered), model.metadata.fineUpdateIterations);
}

} // namespace

TEST(SequenceAdaptation, FineUpdateLearnsTheSequencesKnownMotionOnACopy)
{
  at::set_num_threads(2);
  const ImageSequence sequence = Breathing();
  const Model model = LoadModel(DefaultModelPath()); // the shipped model has a fine update
  ASSERT_TRUE(model.fineUpdate);
  const Model untouched = CloneModel(model);
  AdaptationOptions options;
  options.fineUpdateSteps = 40;
  options.fineUpdatePairs = 16;
  options.seed = 7;
  int steps = 0;
  const Model first =
    AdaptFineUpdateToSequence(model, sequence, options, [&](const FineUpdateTrainingProgress &) { ++steps; });
  EXPECT_EQ(steps, 40);
  EXPECT_EQ(Difference(*model.fineUpdate, *untouched.fineUpdate), 0.0); // the model given is left as it is
  EXPECT_EQ(Difference(model, first), 0.0);                             // the network learns nothing here
  EXPECT_EQ(Difference(*first.fineUpdate, *AdaptFineUpdateToSequence(model, sequence, options).fineUpdate), 0.0);
  const double before = FineUpdateErrorOnNewPairs(model, sequence);
  const double after = FineUpdateErrorOnNewPairs(first, sequence);
  std::cout << "fine update on new known-motion pairs of the sequence: " << before << " -> " << after << " px\n";
  EXPECT_LT(after, 0.95 * before) << "before " << before << " px, after " << after << " px";
}

TEST(SequenceAdaptation, NetworkLearnsTheSequencesKnownMotion)
{
  at::set_num_threads(1); // two threads beside another test's slow both down many times over
  const ImageSequence sequence = Breathing();
  const Model model = LoadModel(DefaultModelPath());
  AdaptationOptions options;
  options.steps = 20;
  options.seed = 7;
  const double before = NetworkErrorOnNewPairs(model, sequence);
  const double after = NetworkErrorOnNewPairs(AdaptToSequence(model, sequence, options), sequence);
  std::cout << "network on new known-motion pairs of the sequence: " << before << " -> " << after << " px\n";
  EXPECT_LT(after, 0.9 * before) << "before " << before << " px, after " << after << " px";
}

TEST(SequenceAdaptation, LowersTheUnsupervisedLossOnItsTarget)
{
  at::set_num_threads(2);
  const ImageSequence sequence = Breathing();
  // The shipped model, as --adaptationSteps adapts it: a fresh network's loss wanders before it falls.
  const Model model = LoadModel(DefaultModelPath());
  AdaptationOptions options;
  options.steps = 20;
  options.batchSize = 2;
  options.seed = 7;
  const double before = TargetLoss(model, sequence);
  const double after = TargetLoss(AdaptToSequence(model, sequence, options), sequence);
  EXPECT_LT(after, 0.9 * before) << "before " << before << ", after " << after;
}

TEST(SequenceAdaptation, ChangesACopyReproduciblyAndLeavesTheModel)
{
  at::set_num_threads(1);
  const ImageSequence sequence = Breathing();
  const Model model = SmallNetwork();
  const Model before = SmallNetwork(); // the same weights, to compare with afterwards
  AdaptationOptions options;
  options.steps = 2;
  options.batchSize = 1;
  options.seed = 7;
  int steps = 0;
  const Model first = AdaptToSequence(model, sequence, options, [&](const TrainingProgress &) { ++steps; });
  const Model second = AdaptToSequence(model, sequence, options);
  EXPECT_EQ(steps, 2);
  EXPECT_EQ(Difference(model, before), 0.0);   // the model given is left as it is
  EXPECT_GT(Difference(first, model), 0.0);    // the copy learned
  EXPECT_EQ(Difference(first, second), 0.0);  // the same seed, the same copy
  EXPECT_EQ(first.metadata.trainingSteps, model.metadata.trainingSteps + 2);
  options.seed = 8;
  EXPECT_GT(Difference(AdaptToSequence(model, sequence, options), first), 0.0);
}

TEST(SequenceAdaptation, RefusesWhatItCannotAdaptTo)
{
  const ImageSequence sequence = Breathing();
  AdaptationOptions options;
  EXPECT_THROW(AdaptToSequence(SmallNetwork(), sequence, options), std::invalid_argument); // no step
  options.steps = 1;
  ImageSequence single;
  single.frames.push_back(sequence.frames.front());
  single.timestamps.push_back(0.0);
  EXPECT_THROW(AdaptToSequence(SmallNetwork(), single, options), std::invalid_argument);
  AdaptationOptions share = options;
  share.knownMotionShare = 1.5;
  EXPECT_THROW(AdaptToSequence(SmallNetwork(), sequence, share), std::invalid_argument);
  EXPECT_THROW(AdaptFineUpdateToSequence(SmallNetwork(), sequence, options), std::invalid_argument); // none to adapt
}
