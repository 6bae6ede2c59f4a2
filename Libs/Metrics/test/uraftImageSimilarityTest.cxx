#include "uraftImageSimilarity.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace
{

using uraft::ImageType;

ImageType::Pointer MakeImage(unsigned int nx, unsigned int ny, unsigned int seed = 1)
{
  auto image = ImageType::New();
  ImageType::SizeType size = { { nx, ny } };
  image->SetRegions(size);
  const double spacing[2] = { 0.3, 0.3 };
  const double origin[2] = { 5.0, -3.0 };
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->Allocate();
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> noise(0.0f, 40.0f);
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    it.Set(100.0f + 60.0f * static_cast<float>(std::sin(0.2 * i[0]) * std::cos(0.15 * i[1])) + noise(random));
  }
  return image;
}

ImageType::Pointer Map(const ImageType * image, float scale, float offset)
{
  auto result = ImageType::New();
  result->CopyInformation(image);
  result->SetRegions(image->GetLargestPossibleRegion());
  result->Allocate();
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(result, result->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(scale * image->GetPixel(it.GetIndex()) + offset);
  }
  return result;
}

TEST(NCC, KnownValues)
{
  const auto a = MakeImage(64, 48);
  EXPECT_NEAR(uraft::NormalizedCrossCorrelation(a, a), 1.0, 1e-12);
  EXPECT_NEAR(uraft::NormalizedCrossCorrelation(a, Map(a, 2.5f, -7.0f)), 1.0, 1e-6);
  EXPECT_NEAR(uraft::NormalizedCrossCorrelation(a, Map(a, -1.0f, 0.0f)), -1.0, 1e-6);
  const auto b = MakeImage(64, 48, 2);
  const double partial = uraft::NormalizedCrossCorrelation(a, b);
  EXPECT_GT(partial, 0.5);
  EXPECT_LT(partial, 0.99);
  EXPECT_DOUBLE_EQ(uraft::NormalizedCrossCorrelation(a, Map(a, 0.0f, 3.0f)), 0.0);
  uraft::MetricRegion inner;
  inner.borderMargin = 5;
  EXPECT_NEAR(uraft::NormalizedCrossCorrelation(a, a, inner), 1.0, 1e-12);
  EXPECT_THROW(uraft::NormalizedCrossCorrelation(a, MakeImage(64, 47)), std::invalid_argument);
}

TEST(NCC, LeavesOutNonFinitePixels)
{
  const auto a = MakeImage(64, 48);
  const auto b = Map(a, 2.0f, 1.0f);
  b->SetPixel({ { 3, 4 } }, std::numeric_limits<float>::quiet_NaN());
  a->SetPixel({ { 10, 20 } }, std::numeric_limits<float>::infinity());
  EXPECT_NEAR(uraft::NormalizedCrossCorrelation(a, b), 1.0, 1e-6);
  const auto allNaN = Map(a, 0.0f, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THROW(uraft::NormalizedCrossCorrelation(a, allNaN), std::invalid_argument);
}

TEST(MSSSIM, ScalesFollowImageSize)
{
  EXPECT_EQ(uraft::MSSSIMScales({ { 161, 200 } }), 5u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 160, 200 } }), 4u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 128, 128 } }), 4u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 96, 128 } }), 4u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 80, 128 } }), 3u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 81, 128 } }), 4u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 21, 21 } }), 2u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 20, 21 } }), 1u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 11, 11 } }), 1u);
  EXPECT_EQ(uraft::MSSSIMScales({ { 10, 11 } }), 0u);
}

TEST(MSSSIM, IdenticalImagesGiveOne)
{
  for (const unsigned int n : { 161u, 200u, 128u, 21u, 14u })
  {
    const auto a = MakeImage(n, n + 7);
    EXPECT_NEAR(uraft::MultiScaleSSIM(a, a), 1.0, 1e-12) << n;
  }
}

TEST(MSSSIM, ConstantImagesGiveTheLuminanceTerm)
{
  // Constant images: contrast-structure is 1 at every scale, the luminance term at the coarsest is
  // (2 a b + C1) / (a^2 + b^2 + C1), raised to the renormalized weight of the 4th scale (128 px: 4 scales).
  auto a = MakeImage(128, 128);
  a->FillBuffer(100.0f);
  auto b = Map(a, 1.0f, 10.0f);
  uraft::MSSSIMParameters parameters;
  parameters.dynamicRange = 255.0;
  const double c1 = std::pow(0.01 * 255.0, 2);
  const double luminance = (2.0 * 100.0 * 110.0 + c1) / (100.0 * 100.0 + 110.0 * 110.0 + c1);
  const double exponent = 0.2363 / (0.0448 + 0.2856 + 0.3001 + 0.2363);
  EXPECT_NEAR(uraft::MultiScaleSSIM(a, b, parameters), std::pow(luminance, exponent), 1e-9);
}

TEST(MSSSIM, DecreasesWithDistortion)
{
  const auto a = MakeImage(180, 170);
  const auto b = MakeImage(180, 170, 2); // same structure, other noise
  const double similar = uraft::MultiScaleSSIM(a, b);
  const double inverted = uraft::MultiScaleSSIM(a, Map(a, -1.0f, 300.0f));
  EXPECT_LT(similar, 0.99);
  EXPECT_GT(similar, 0.3);
  EXPECT_LT(inverted, similar);
  EXPECT_GE(inverted, 0.0);
  EXPECT_THROW(uraft::MultiScaleSSIM(a, MakeImage(8, 8)), std::invalid_argument);
  EXPECT_THROW(uraft::MultiScaleSSIM(MakeImage(8, 8), MakeImage(8, 8)), std::invalid_argument);
}

} // namespace
