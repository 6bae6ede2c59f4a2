#include "uraftModelDiagnostics.h"
#include "uraftSpatialTransformer.h"

#include <gtest/gtest.h>

using namespace uraft;

namespace
{

/** A 64 x 64 smoothed-noise texture and a copy displaced by `flow` pixels (constant), fixed(x) = moving(x + u). */
TrainingSample
TexturePair(double flowX, double flowY)
{
  auto generator = at::detail::createCPUGenerator(5);
  auto texture = torch::nn::functional::avg_pool2d(at::rand({ 1, 1, 72, 72 }, generator),
                                                   torch::nn::functional::AvgPool2dFuncOptions(3).stride(1));
  auto moving = texture.slice(2, 3, 67).slice(3, 3, 67) * 255;
  auto flow = torch::zeros({ 1, 2, 64, 64 });
  flow.select(1, 0).fill_(flowX);
  flow.select(1, 1).fill_(flowY);
  return { WarpImage(moving, flow), moving, flow };
}

} // namespace

TEST(ModelDiagnostics, MeasuresWhatTheCorrelationDoes)
{
  torch::manual_seed(2);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  model.metadata.iterations = 3;
  const ModelDiagnostics still = DiagnoseModel(model, { TexturePair(0.0, 0.0) }, { 1, 3 });
  ASSERT_EQ(still.endPointErrorByIterations.size(), 2u);
  EXPECT_EQ(still.endPointErrorByIterations[0].first, 1);
  EXPECT_EQ(still.endPointErrorByIterations[1].first, 3);
  EXPECT_EQ(still.zeroMotionDistance, 0.0);
  EXPECT_GE(still.correlationPeakDistance, 0.0);
  EXPECT_GE(still.selfMatchFraction, 0.0);
  EXPECT_LE(still.selfMatchFraction, 1.0);

  // A shift of 16 pixels is 2 feature cells.
  const ModelDiagnostics shifted = DiagnoseModel(model, { TexturePair(16.0, 0.0) }, { 1 });
  EXPECT_NEAR(shifted.zeroMotionDistance, 2.0, 1e-5);
  EXPECT_GE(shifted.endPointErrorFromTruth, 0.0);
  EXPECT_TRUE(model.network->is_training()) << "the network's mode is restored";

  EXPECT_THROW(DiagnoseModel(model, {}), std::invalid_argument);
  TrainingSample unlabelled = TexturePair(0.0, 0.0);
  unlabelled.trueFlow = torch::Tensor();
  EXPECT_THROW(DiagnoseModel(model, { unlabelled }), std::invalid_argument);
}
