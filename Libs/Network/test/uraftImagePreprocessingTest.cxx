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
