#include "uraftImagePreprocessing.h"

#include <gtest/gtest.h>

#include <limits>

using namespace uraft;

TEST(NormalizeIntensity, PercentilesMapToMinusOneAndOneAsTorchQuantileGivesThem)
{
  torch::manual_seed(4);
  auto images = torch::rand({ 2, 1, 37, 51 }) * 200.0 + 20.0;
  images[1][0][3][4] = std::numeric_limits<float>::quiet_NaN();
  const IntensityNormalization normalization{ 2.0, 97.0 };
  const auto normalized = NormalizeIntensity(images, normalization);
  for (int64_t i = 0; i < 2; ++i)
  {
    const auto flat = images[i].reshape({ -1 });
    const auto values = flat.masked_select(torch::isfinite(flat));
    const double lower = torch::quantile(values, 0.02).item<double>();
    const double upper = torch::quantile(values, 0.97).item<double>();
    const auto expected = (torch::where(torch::isfinite(images[i]), images[i], torch::full({}, lower)) - lower) *
                            (2.0 / (upper - lower)) -
                          1.0;
    EXPECT_TRUE(torch::allclose(normalized[i], expected, 1e-4, 1e-5)) << "image " << i;
  }
  EXPECT_FLOAT_EQ(normalized[1][0][3][4].item<float>(), -1.0f); // a non-finite pixel goes to the lower percentile
}

TEST(NormalizeIntensity, ConstantImagesBecomeZero)
{
  const auto normalized = NormalizeIntensity(torch::full({ 1, 1, 16, 16 }, 9.0));
  EXPECT_EQ(normalized.abs().max().item<float>(), 0.0f);
}

TEST(ResizeFlows, KeepsPixelCentresAndRescalesTheVectorsToTheNewPixels)
{
  // u(x, y) = (3 + 0.1 x, -2 + 0.05 y) pixels on a 40 x 60 grid. Pixel x' of a grid half as wide has its centre at
  // x = 2 x' + 0.5, and there the same motion measures u / 2 of its pixels. Linear fields resample exactly away
  // from the border, where the antialiasing filter is cut.
  const auto x = torch::arange(60, torch::kFloat).view({ 1, 1, 1, 60 }).expand({ 1, 1, 40, 60 });
  const auto y = torch::arange(40, torch::kFloat).view({ 1, 1, 40, 1 }).expand({ 1, 1, 40, 60 });
  const auto flows = torch::cat({ 3.0 + 0.1 * x, -2.0 + 0.05 * y }, 1);
  const auto half = ResizeFlows(flows, 20, 30);
  ASSERT_EQ(half.sizes(), (std::vector<int64_t>{ 1, 2, 20, 30 }));
  const auto xHalf = torch::arange(30, torch::kFloat).view({ 1, 1, 1, 30 }).expand({ 1, 1, 20, 30 });
  const auto yHalf = torch::arange(20, torch::kFloat).view({ 1, 1, 20, 1 }).expand({ 1, 1, 20, 30 });
  const auto expected = torch::cat({ (3.0 + 0.1 * (2.0 * xHalf + 0.5)) / 2.0, (-2.0 + 0.05 * (2.0 * yHalf + 0.5)) / 2.0 }, 1);
  auto interior = [](const torch::Tensor & t, int64_t border) {
    return t.slice(2, border, t.size(2) - border).slice(3, border, t.size(3) - border);
  };
  EXPECT_TRUE(torch::allclose(interior(half, 1), interior(expected, 1), 1e-5, 1e-5));
  // Back to the first grid: the field it came from.
  EXPECT_TRUE(torch::allclose(interior(ResizeFlows(half, 40, 60), 3), interior(flows, 3), 1e-5, 1e-5));
  // The same size is the same tensor.
  EXPECT_TRUE(ResizeFlows(flows, 40, 60).is_same(flows));
}
