#include "uraftFeatureMapTestUtilities.h"
#include "uraftModelDiagnostics.h"
#include "uraftSpatialTransformer.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace uraft;
using uraft::test::UniformFlow;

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

namespace
{
/** (1, h w, h, w) features: cell k of the map holds the unit vector e_{k / share}, so that `share` consecutive cells
 *  (row by row) have equal features. */
torch::Tensor
OneHotFeatures(int64_t height, int64_t width, int64_t share = 1)
{
  const auto cells = height * width;
  auto features = torch::zeros({ cells, cells });
  for (int64_t k = 0; k < cells; ++k)
  {
    features[k / share][k] = 1.0f;
  }
  return features.reshape({ 1, cells, height, width });
}
} // namespace

TEST(ModelDiagnostics, CorrelationMeasuresOfKnownFeatures)
{
  // Distinct features: every cell matches itself, and its correlation peaks where it is.
  const auto distinct = OneHotFeatures(4, 6);
  auto m = MeasureCorrelation(distinct, distinct, UniformFlow(distinct, 0, 0), 2);
  EXPECT_DOUBLE_EQ(m.selfMatchFraction, 1.0);
  EXPECT_DOUBLE_EQ(m.peakDistance, 0.0);
  EXPECT_DOUBLE_EQ(m.zeroMotionDistance, 0.0);

  // The same features for a true flow of one cell (8 pixels) to the right and one down: the peak stays at the
  // unmoved cell, sqrt(2) cells from every true match.
  m = MeasureCorrelation(distinct, distinct, UniformFlow(distinct, 8, 8), 2);
  EXPECT_NEAR(m.peakDistance, std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(m.zeroMotionDistance, std::sqrt(2.0), 1e-6);

  // The moving features shifted by one cell to the right, as a flow of 8 pixels moves them: in columns 0 to 4 the
  // peak is the true match. Column 5's match leaves the map; among its equal (zero) correlations in reach the peak
  // is the first cell, (3, max(0, y - 2)), 3, sqrt(10), sqrt(13) and sqrt(13) cells from (6, y) in rows 0 to 3.
  const auto shifted = torch::roll(distinct, { 1 }, { 3 });
  m = MeasureCorrelation(distinct, shifted, UniformFlow(distinct, 8, 0), 2);
  EXPECT_NEAR(m.peakDistance, (3.0 + std::sqrt(10.0) + 2.0 * std::sqrt(13.0)) / 24.0, 1e-6);
  EXPECT_NEAR(m.zeroMotionDistance, 1.0, 1e-6);

  // Pairs of cells with equal features: the first of each pair is its own best match, the second is not.
  m = MeasureCorrelation(OneHotFeatures(4, 6, 2), OneHotFeatures(4, 6, 2), UniformFlow(distinct, 0, 0), 2);
  EXPECT_DOUBLE_EQ(m.selfMatchFraction, 0.5);
  // All cells equal: only the first matches itself.
  m = MeasureCorrelation(OneHotFeatures(4, 6, 24), OneHotFeatures(4, 6, 24), UniformFlow(distinct, 0, 0), 2);
  EXPECT_DOUBLE_EQ(m.selfMatchFraction, 1.0 / 24.0);
}
