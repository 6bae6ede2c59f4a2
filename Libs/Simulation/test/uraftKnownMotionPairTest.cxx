#include "uraftKnownMotionPair.h"

#include "uraftFrameWarp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{

using namespace uraft;

/** A textured frame of `width` x `height` pixels of 0.3 mm, dark outside columns [left, right). */
ImageType::Pointer
Frame(unsigned width, unsigned height, unsigned left, unsigned right)
{
  auto frame = ImageType::New();
  frame->SetRegions(ImageType::SizeType{ { width, height } });
  frame->SetSpacing(0.3);
  frame->Allocate();
  frame->FillBuffer(0.0f);
  for (unsigned y = 0; y < height; ++y)
  {
    for (unsigned x = left; x < right; ++x)
    {
      frame->SetPixel({ { x, y } }, 60.0f + 50.0f * static_cast<float>(std::sin(0.3 * x) * std::cos(0.2 * y)));
    }
  }
  return frame;
}

double
LargestMagnitude(const DisplacementFieldType * field)
{
  double largest = 0.0;
  const auto * vectors = field->GetBufferPointer();
  for (size_t i = 0; i < field->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
  {
    largest = std::max(largest, static_cast<double>(vectors[i].GetNorm()));
  }
  return largest;
}

TEST(KnownMotionPair, FixedIsTheFrameWarpedByTheTruthDeterministically)
{
  const auto frame = Frame(96, 80, 0, 96);
  KnownMotionOptions options;
  options.maximumDisplacement = 4.0;
  options.correlationLength = 24.0;
  const auto pair = MakeKnownMotionPair(frame, options, 5);
  ASSERT_EQ(pair.truth->GetLargestPossibleRegion(), frame->GetLargestPossibleRegion());
  EXPECT_NEAR(LargestMagnitude(pair.truth), 4.0 * 0.3, 0.05 * 4.0 * 0.3);
  const auto warped = WarpFrame(frame, pair.truth);
  const size_t count = frame->GetLargestPossibleRegion().GetNumberOfPixels();
  EXPECT_TRUE(
    std::equal(warped->GetBufferPointer(), warped->GetBufferPointer() + count, pair.fixed->GetBufferPointer()));
  // The moving image is the frame with another gain and new speckle: brighter on average, never identical.
  double frameSum = 0.0, movingSum = 0.0;
  for (size_t i = 0; i < count; ++i)
  {
    frameSum += frame->GetBufferPointer()[i];
    movingSum += pair.moving->GetBufferPointer()[i];
  }
  EXPECT_NEAR(movingSum / frameSum, options.gain, 0.03);
  const auto again = MakeKnownMotionPair(frame, options, 5);
  EXPECT_TRUE(std::equal(again.moving->GetBufferPointer(), again.moving->GetBufferPointer() + count,
                         pair.moving->GetBufferPointer()));
  const auto other = MakeKnownMotionPair(frame, options, 6);
  EXPECT_FALSE(std::equal(other.fixed->GetBufferPointer(), other.fixed->GetBufferPointer() + count,
                          pair.fixed->GetBufferPointer()));
}

TEST(KnownMotionPair, ImagedAreaSquaredAndShrunkKeepsTheWholeArea)
{
  // Content in columns 20..139 of a 200 x 100 frame: the area is 120 x 100, its square 120 x 120 about it.
  std::vector<ImageType::Pointer> frames{ Frame(200, 100, 20, 140) };
  const auto area = ImagedArea(frames);
  EXPECT_EQ(area.GetIndex(0), 20);
  EXPECT_EQ(area.GetSize(0), 120U);
  EXPECT_EQ(area.GetSize(1), 100U);
  const auto square = SquareAround(area);
  EXPECT_EQ(square.GetSize(0), 120U);
  EXPECT_EQ(square.GetSize(1), 120U);
  EXPECT_EQ(square.GetIndex(0), 20);
  EXPECT_EQ(square.GetIndex(1), -10);
  const auto shrunk = CropAndDownsample(frames.front(), square, 60);
  EXPECT_EQ(shrunk->GetLargestPossibleRegion().GetSize(), (ImageType::SizeType{ { 60, 60 } }));
  EXPECT_NEAR(shrunk->GetSpacing()[0], 0.6, 1e-9);
  // The rows beyond the frame are 0; the middle row is the frame's content.
  EXPECT_EQ(shrunk->GetPixel({ { 30, 1 } }), 0.0f);
  EXPECT_GT(shrunk->GetPixel({ { 30, 30 } }) + shrunk->GetPixel({ { 31, 30 } }), 0.0f);
  itk::ImageRegion<2> outside({ { 500, 500 } }, { { 10, 10 } });
  EXPECT_THROW(CropAndDownsample(frames.front(), outside, 8), std::invalid_argument);
}

} // namespace
