#include "uraftSequenceAdaptation.h"

#include "uraftRespiratorySimulation.h"

#include <gtest/gtest.h>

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

/** Largest absolute difference between the two models' parameters. */
double Difference(const Model & a, const Model & b)
{
  const auto parameters = b.network->named_parameters();
  double largest = 0.0;
  for (const auto & parameter : a.network->named_parameters())
  {
    largest = std::max(largest, (parameter.value() - parameters[parameter.key()]).abs().max().item<double>());
  }
  return largest;
}

} // namespace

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
}
