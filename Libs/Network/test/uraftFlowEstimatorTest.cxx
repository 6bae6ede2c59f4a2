#include "uraftFlowEstimator.h"
#include "uraftSpatialTransformer.h"

#include "uraftImagePreprocessing.h"

#include <ATen/autocast_mode.h>
#include <gtest/gtest.h>

#include <limits>

using namespace uraft;

namespace
{

Model
UntrainedModel()
{
  torch::manual_seed(2);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  model.metadata.iterations = 2;
  return model;
}

} // namespace

TEST(FlowEstimator, AnySizeFromTheMinimumGivesAFlowOfThatSize)
{
  FlowEstimator estimator(UntrainedModel());
  for (auto size : std::vector<std::pair<int64_t, int64_t>>{ { 16, 16 }, { 37, 50 }, { 72, 64 } })
  {
    auto fixed = torch::rand({ size.first, size.second }) * 255;
    auto moving = torch::rand({ size.first, size.second }) * 255;
    auto flow = estimator.Estimate(fixed, moving);
    EXPECT_EQ(flow.sizes(), (std::vector<int64_t>{ 2, size.first, size.second }));
    EXPECT_TRUE(torch::isfinite(flow).all().item<bool>());
  }
  EXPECT_THROW(estimator.Estimate(torch::rand({ 8, 40 }), torch::rand({ 8, 40 })), std::runtime_error);
  EXPECT_THROW(estimator.Estimate(torch::rand({ 40, 40 }), torch::rand({ 40, 48 })), std::runtime_error);
}

TEST(FlowEstimator, ConstantAndNaNImagesDoNotBreakIt)
{
  FlowEstimator estimator(UntrainedModel());
  auto constant = torch::full({ 32, 32 }, 7.0);
  EXPECT_TRUE(torch::isfinite(estimator.Estimate(constant, constant)).all().item<bool>());
  auto withNaN = torch::rand({ 32, 32 });
  withNaN[3][4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(torch::isfinite(estimator.Estimate(withNaN, withNaN)).all().item<bool>());
}

TEST(FlowEstimator, ReusesTheReferenceAcrossFrames)
{
  FlowEstimator estimator(UntrainedModel());
  auto reference = torch::rand({ 48, 48 });
  auto frame = torch::rand({ 48, 48 });
  estimator.SetReference(reference);
  auto viaReference = estimator.EstimateToReference(frame);
  auto direct = estimator.Estimate(reference, frame);
  EXPECT_TRUE(torch::allclose(viaReference, direct, 1e-5, 1e-5));
}

TEST(FlowEstimator, EstimateEncodesANewOrChangedFixedImageAgain)
{
  FlowEstimator reused(UntrainedModel());
  auto reference = torch::rand({ 48, 48 });
  auto frame = torch::rand({ 48, 48 });
  const auto first = reused.Estimate(reference, frame);
  EXPECT_TRUE(torch::equal(reused.Estimate(reference, frame), first));
  // Changed in place: the cached encoding must not be used.
  reference.mul_(0.5).add_(torch::rand({ 48, 48 }));
  FlowEstimator fresh(UntrainedModel());
  EXPECT_TRUE(torch::allclose(reused.Estimate(reference, frame), fresh.Estimate(reference, frame), 1e-5, 1e-5));
  EXPECT_FALSE(torch::allclose(reused.Estimate(reference, frame), first, 1e-3, 1e-3));
}

TEST(FlowEstimator, ZeroMotionCalibrationSubtractsTheStillPairsEstimate)
{
  FlowEstimator calibrated(UntrainedModel());
  FlowEstimator raw(UntrainedModel());
  EXPECT_TRUE(calibrated.GetZeroMotionCalibration());
  raw.SetZeroMotionCalibration(false);
  auto reference = torch::rand({ 48, 48 });
  auto frame = torch::rand({ 48, 48 });
  const auto stillRaw = raw.Estimate(reference, reference);
  ASSERT_GT(stillRaw.abs().max().item<double>(), 1e-3) << "an untrained network should answer a still pair";
  const auto zeros = torch::zeros_like(stillRaw);
  EXPECT_TRUE(torch::allclose(calibrated.Estimate(reference, reference), zeros, 0.0, 1e-5));
  EXPECT_TRUE(torch::allclose(calibrated.Estimate(reference, frame), raw.Estimate(reference, frame) - stillRaw, 1e-5, 1e-5));
  // A new iteration count and a new reference each get their own still-pair answer.
  calibrated.SetIterations(3);
  EXPECT_TRUE(torch::allclose(calibrated.Estimate(reference, reference), zeros, 0.0, 1e-5));
  auto other = torch::rand({ 48, 48 });
  EXPECT_TRUE(torch::allclose(calibrated.Estimate(other, other), zeros, 0.0, 1e-5));
}

TEST(FlowEstimator, AModelsFineUpdateCorrectsEveryEstimateUnlessItIsTurnedOff)
{
  torch::manual_seed(5);
  const auto fixed = torch::rand({ 70, 90 });
  const auto moving = torch::rand({ 70, 90 });
  FlowEstimator plain(UntrainedModel());
  const auto network = plain.Estimate(fixed, moving);
  EXPECT_EQ(plain.FineUpdateIterations(), 0);

  // A fine update whose last layer adds (0.25, -0.5) px every iteration, whatever it sees.
  Model model = UntrainedModel();
  model.fineUpdate = FineUpdateBlock();
  model.metadata.fineUpdateIterations = 2;
  {
    torch::NoGradGuard noGrad;
    model.fineUpdate->named_parameters()["layers.10.weight"].zero_();
    auto bias = model.fineUpdate->named_parameters()["layers.10.bias"];
    const auto blocks = FineUpdateBlockImpl::BlockSize * FineUpdateBlockImpl::BlockSize;
    bias.slice(0, 0, blocks).fill_(0.25);
    bias.slice(0, blocks).fill_(-0.5);
  }
  FlowEstimator fine(model);
  EXPECT_EQ(fine.FineUpdateIterations(), 2);
  const auto corrected = fine.Estimate(fixed, moving);
  ASSERT_EQ(corrected.sizes(), network.sizes());
  EXPECT_NEAR((corrected[0] - network[0]).mean().item<double>(), 0.5, 1e-4);
  EXPECT_NEAR((corrected[1] - network[1]).mean().item<double>(), -1.0, 1e-4);
  fine.SetFineUpdateIterations(0);
  EXPECT_TRUE(torch::allclose(fine.Estimate(fixed, moving), network, 1e-5, 1e-5));
}

TEST(FlowEstimator, MemoryBudgetRefusesHugeFramesClearly)
{
  FlowEstimator estimator(UntrainedModel());
  estimator.SetMemoryBudget(1e6);
  try
  {
    estimator.Estimate(torch::rand({ 256, 256 }), torch::rand({ 256, 256 }));
    FAIL() << "no error";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("memory budget"), std::string::npos);
  }
}

TEST(FlowEstimator, CudaRequestIsClearOnACpuBuild)
{
  if (torch::cuda::is_available())
  {
    GTEST_SKIP() << "CUDA is available here";
  }
  try
  {
    ParseDevice("cuda");
    FAIL() << "no error";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("CUDA is unavailable"), std::string::npos);
  }
  EXPECT_TRUE(ParseDevice("cpu").is_cpu());
  EXPECT_THROW(ParseDevice("tpu"), std::runtime_error);
}

TEST(FlowEstimator, PrecisionNamesAndTheAutomaticChoice)
{
  for (auto precision : { InferencePrecision::Auto, InferencePrecision::Float32, InferencePrecision::BFloat16 })
  {
    EXPECT_EQ(ParseInferencePrecision(ToString(precision)), precision);
  }
  EXPECT_THROW(ParseInferencePrecision("half"), std::invalid_argument);
  FlowEstimator estimator(UntrainedModel());
  EXPECT_EQ(estimator.GetPrecision(), InferencePrecision::Auto);
  EXPECT_EQ(estimator.UsesBFloat16(), CPUHasNativeBFloat16());
  estimator.SetPrecision(InferencePrecision::Float32);
  EXPECT_FALSE(estimator.UsesBFloat16());
  estimator.SetPrecision(InferencePrecision::BFloat16);
  EXPECT_TRUE(estimator.UsesBFloat16());
}

TEST(FlowEstimator, BFloat16AgreesWithFloat32AndLeavesNoAutocastBehind)
{
  FlowEstimator single(UntrainedModel());
  FlowEstimator half(UntrainedModel());
  single.SetPrecision(InferencePrecision::Float32);
  half.SetPrecision(InferencePrecision::BFloat16);
  auto reference = torch::rand({ 64, 64 }) * 255;
  auto frame = torch::roll(reference, { 1, 2 }, { 0, 1 });
  const auto expected = single.Estimate(reference, frame);
  const auto reduced = half.Estimate(reference, frame);
  EXPECT_EQ(reduced.scalar_type(), torch::kFloat);
  // bfloat16 keeps 8 significant bits. An untrained network's flow is small (about 0.1 px), so the bound is in
  // pixels; the benchmark measures what bfloat16 does to a trained model's accuracy (Docs/Results.md).
  ASSERT_GT(expected.abs().mean().item<double>(), 1e-3);
  EXPECT_LT((reduced - expected).abs().mean().item<double>(), 0.02);
  EXPECT_FALSE(at::autocast::is_cpu_enabled());
  EXPECT_TRUE(torch::equal(single.Estimate(reference, frame), expected)) << "float32 must be unaffected afterwards";
}

TEST(FlowEstimator, ChangingThePrecisionEncodesTheReferenceAgain)
{
  FlowEstimator switched(UntrainedModel());
  FlowEstimator direct(UntrainedModel());
  switched.SetPrecision(InferencePrecision::Float32);
  direct.SetPrecision(InferencePrecision::BFloat16);
  auto reference = torch::rand({ 48, 48 });
  auto frame = torch::rand({ 48, 48 });
  switched.SetReference(reference);
  switched.SetPrecision(InferencePrecision::BFloat16);
  direct.SetReference(reference);
  EXPECT_TRUE(torch::allclose(switched.EstimateToReference(frame), direct.EstimateToReference(frame), 1e-5, 1e-5));
}

TEST(FlowEstimator, AtANetworkScaleTheNetworkSeesResampledImagesAndItsFieldComesBack)
{
  FlowEstimator estimator(UntrainedModel());
  EXPECT_EQ(estimator.GetNetworkScale(), 1.0);
  torch::manual_seed(3);
  const auto fixed = torch::rand({ 96, 128 }) * 255;
  const auto moving = torch::rand({ 96, 128 }) * 255;
  const auto initial = torch::rand({ 2, 96, 128 }) * 4 - 2;
  const auto full = estimator.Estimate(fixed, moving, initial);
  estimator.SetCorrelationMode(CorrelationMode::AllPairs); // (H W)^2: a sixteenth at half scale
  const double fullMemory = estimator.CorrelationMemoryBytes(1024, 1024);
  estimator.SetNetworkScale(0.5);
  const auto half = estimator.Estimate(fixed, moving, initial);
  ASSERT_EQ(half.sizes(), full.sizes());
  EXPECT_FALSE(torch::allclose(half, full, 1e-3, 1e-3));
  EXPECT_NEAR(estimator.CorrelationMemoryBytes(1024, 1024), fullMemory / 16.0, 0.01 * fullMemory);
  estimator.SetCorrelationMode(CorrelationMode::Auto);

  // The same network given the half-size images and initial flow, its field taken back to the full grid.
  FlowEstimator onHalfImages(UntrainedModel());
  auto shrink = [](const torch::Tensor & image) { return ResizeImages(image.unsqueeze(0).unsqueeze(0), 48, 64)[0][0]; };
  const auto small = onHalfImages.Estimate(shrink(fixed), shrink(moving), ResizeFlows(initial.unsqueeze(0), 48, 64)[0]);
  EXPECT_TRUE(torch::allclose(half, ResizeFlows(small.unsqueeze(0), 96, 128)[0], 1e-4, 1e-4));

  // A reference set before the scale changes is encoded again at the new scale.
  estimator.SetReference(fixed);
  estimator.SetNetworkScale(1.0);
  EXPECT_TRUE(torch::allclose(estimator.EstimateToReference(moving, initial), full, 1e-5, 1e-5));

  // Above 1 the network sees the images upsampled.
  estimator.SetNetworkScale(2.0);
  auto grow = [](const torch::Tensor & image) { return ResizeImages(image.unsqueeze(0).unsqueeze(0), 192, 256)[0][0]; };
  const auto large = onHalfImages.Estimate(grow(fixed), grow(moving), ResizeFlows(initial.unsqueeze(0), 192, 256)[0]);
  EXPECT_TRUE(torch::allclose(estimator.Estimate(fixed, moving, initial),
                              ResizeFlows(large.unsqueeze(0), 96, 128)[0], 1e-4, 1e-4));

  for (const double wrong : { 0.0, -0.5, 4.5, std::numeric_limits<double>::quiet_NaN() })
  {
    EXPECT_THROW(estimator.SetNetworkScale(wrong), std::runtime_error) << wrong;
  }
  EXPECT_THROW(estimator.EstimateToReference(moving, torch::zeros({ 2, 48, 64 })), std::runtime_error);
}

TEST(FlowEstimator, ResidualPassesRegisterWhatTheFieldLeavesAndComposeIt)
{
  torch::manual_seed(5);
  const auto fixed = torch::rand({ 64, 80 }) * 255;
  const auto moving = torch::rand({ 64, 80 }) * 255;
  const auto initial = torch::rand({ 2, 64, 80 }) * 4 - 2;
  FlowEstimator estimator(UntrainedModel());
  EXPECT_EQ(estimator.GetResidualPasses(), 0);
  estimator.SetCorrelationMode(CorrelationMode::AllPairs);
  const auto first = estimator.Estimate(fixed, moving, initial);
  const double firstMemory = estimator.CorrelationMemoryBytes(1024, 1024);

  // One pass by hand: the network at twice the resolution on the moving image warped by the first field, from
  // zero; then fixed(x) ~ moving(x + r(x) + u(x + r(x))).
  FlowEstimator atTwice(UntrainedModel());
  atTwice.SetNetworkScale(2.0);
  const auto warped = WarpImage(moving.unsqueeze(0).unsqueeze(0), first.unsqueeze(0))[0][0];
  const auto residual = atTwice.Estimate(fixed, warped);
  const auto composed = residual + WarpImage(first.unsqueeze(0), residual.unsqueeze(0))[0];

  estimator.SetResidualPasses(1);
  EXPECT_TRUE(torch::allclose(estimator.Estimate(fixed, moving, initial), composed, 1e-4, 1e-4));
  EXPECT_NEAR(estimator.CorrelationMemoryBytes(1024, 1024), 16.0 * firstMemory, 0.01 * 16.0 * firstMemory);
  estimator.SetResidualPasses(2); // the second pass starts from the first's composition
  EXPECT_FALSE(torch::allclose(estimator.Estimate(fixed, moving, initial), composed, 1e-3, 1e-3));
  // With the zero-motion calibration a still pair stays exactly still through the passes.
  EXPECT_EQ(estimator.Estimate(fixed, fixed).abs().max().item<float>(), 0.0f);
  estimator.SetResidualPasses(0);
  EXPECT_TRUE(torch::allclose(estimator.Estimate(fixed, moving, initial), first, 1e-5, 1e-5));
  EXPECT_THROW(estimator.SetResidualPasses(-1), std::runtime_error);
}
