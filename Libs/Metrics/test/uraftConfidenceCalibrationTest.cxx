#include "uraftConfidenceCalibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace uraft;

namespace
{

template <typename TImage>
typename TImage::Pointer Grid()
{
  auto image = TImage::New();
  image->SetRegions(typename TImage::SizeType{ { 20, 10 } });
  typename TImage::SpacingType spacing;
  spacing.Fill(0.5);
  image->SetSpacing(spacing);
  image->Allocate(true);
  return image;
}

/** A field that is `error(i)` pixels off a zero truth along x at pixel i, and the confidence `confidence(i)`. */
template <typename TError, typename TConfidence>
void Fill(DisplacementFieldType * estimated, ImageType * confidence, TError error, TConfidence trust)
{
  for (std::size_t i = 0; i < 200; ++i)
  {
    VectorType u;
    u[0] = static_cast<float>(0.5 * error(i)); // mm
    u[1] = 0.0f;
    estimated->GetBufferPointer()[i] = u;
    confidence->GetBufferPointer()[i] = static_cast<float>(trust(i));
  }
}

} // namespace

TEST(ConfidenceCalibration, AConfidenceThatFallsWithTheErrorRanksItPerfectly)
{
  auto estimated = Grid<DisplacementFieldType>();
  auto truth = Grid<DisplacementFieldType>();
  auto confidence = Grid<ImageType>();
  Fill(estimated, confidence, [](std::size_t i) { return 0.01 * i; }, [](std::size_t i) { return std::exp(-0.02 * i); });
  ConfidenceCalibration calibration;
  calibration.Add(confidence, estimated, truth);
  EXPECT_EQ(calibration.Pixels(), 200u);
  EXPECT_NEAR(calibration.RankCorrelation(), 1.0, 1e-12);
  // Errors 0..0.99 and 1..1.99 px: the confident half's mean is a third of the rest's.
  EXPECT_NEAR(calibration.ConfidentErrorRatio(), 0.495 / 1.495, 1e-9);
}

TEST(ConfidenceCalibration, AnUnrelatedConfidenceRanksNothing)
{
  auto estimated = Grid<DisplacementFieldType>();
  auto truth = Grid<DisplacementFieldType>();
  auto confidence = Grid<ImageType>();
  std::mt19937 random(4);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  ConfidenceCalibration calibration;
  for (int pair = 0; pair < 20; ++pair)
  {
    Fill(estimated, confidence, [&](std::size_t) { return uniform(random); }, [&](std::size_t) { return uniform(random); });
    calibration.Add(confidence, estimated, truth);
  }
  EXPECT_NEAR(calibration.RankCorrelation(), 0.0, 0.05);
  EXPECT_NEAR(calibration.ConfidentErrorRatio(), 1.0, 0.1);
}

TEST(ConfidenceCalibration, TheRegionAndTheStrideChooseThePixels)
{
  auto estimated = Grid<DisplacementFieldType>();
  auto truth = Grid<DisplacementFieldType>();
  auto confidence = Grid<ImageType>();
  ConfidenceCalibration calibration;
  MetricRegion region;
  region.borderMargin = 2;
  calibration.Add(confidence, estimated, truth, region, 4); // 16 x 6 inside, every 4th
  EXPECT_EQ(calibration.Pixels(), 24u);
  auto other = DisplacementFieldType::New();
  other->SetRegions(DisplacementFieldType::SizeType{ { 4, 4 } });
  other->Allocate(true);
  EXPECT_THROW(calibration.Add(confidence, other, truth), std::invalid_argument);
}
