#include "uraftDistillationPairs.h"

#include <gtest/gtest.h>

#include <random>

using namespace uraft;

namespace
{

/** `frames` frames of width x height random gray levels (0..255) at 0.3 mm. */
ImageSequence
NoiseSequence(unsigned frames, unsigned width, unsigned height)
{
  std::mt19937 random(5);
  std::uniform_int_distribution<int> level(0, 255);
  ImageSequence sequence;
  for (unsigned i = 0; i < frames; ++i)
  {
    auto frame = ImageType::New();
    ImageType::RegionType region;
    region.SetSize(0, width);
    region.SetSize(1, height);
    frame->SetRegions(region);
    const double spacing[2] = { 0.3, 0.3 };
    frame->SetSpacing(spacing);
    frame->Allocate();
    for (std::size_t k = 0; k < region.GetNumberOfPixels(); ++k)
    {
      frame->GetBufferPointer()[k] = static_cast<float>(level(random));
    }
    sequence.frames.push_back(frame);
    sequence.timestamps.push_back(0.1 * i);
  }
  return sequence;
}

/** A translation by (2, -1) mm of the fixed grid, that notes the sizes it was given. */
struct TranslatingTeacher
{
  std::vector<itk::Size<2>> sizes;
  DisplacementFieldType::Pointer operator()(const ImageType * fixed, const ImageType *)
  {
    sizes.push_back(fixed->GetLargestPossibleRegion().GetSize());
    auto field = DisplacementFieldType::New();
    field->CopyInformation(fixed);
    field->SetRegions(fixed->GetLargestPossibleRegion());
    field->Allocate();
    VectorType shift;
    shift[0] = 2.0f;
    shift[1] = -1.0f;
    field->FillBuffer(shift);
    return field;
  }
};

DistillationPairOptions
SmallPairs()
{
  DistillationPairOptions options;
  options.size = 64;
  options.count = 6;
  options.minimumSide = 100.0;
  options.maximumSide = 150.0;
  options.minimumContent = 0.0;
  options.seed = 3;
  return options;
}

} // namespace

TEST(DistillationPairs, CarryTheTeachersFieldInPixelsOfFramesItRegisteredWhole)
{
  const std::vector<ImageSequence> sequences{ NoiseSequence(4, 160, 120) };
  TranslatingTeacher teacher;
  int reported = 0;
  const TrainingSample pairs = MakeDistillationPairs(
    sequences, [&](const ImageType * f, const ImageType * m) { return teacher(f, m); }, SmallPairs(),
    [&](int done) { reported = done; });

  ASSERT_EQ(pairs.fixed.sizes(), (std::vector<int64_t>{ 6, 1, 64, 64 }));
  ASSERT_EQ(pairs.moving.sizes(), (std::vector<int64_t>{ 6, 1, 64, 64 }));
  ASSERT_EQ(pairs.teacherFlow.sizes(), (std::vector<int64_t>{ 6, 2, 64, 64 }));
  EXPECT_FALSE(pairs.trueFlow.defined()) << "a teacher's field is no ground truth";
  EXPECT_EQ(reported, 6);
  // The teacher's grids have unit spacing: its millimetres are the pairs' pixels.
  EXPECT_NEAR(pairs.teacherFlow.select(1, 0).mean().item<double>(), 2.0, 1e-5);
  EXPECT_NEAR(pairs.teacherFlow.select(1, 1).mean().item<double>(), -1.0, 1e-5);
  // Whole frames, resized so that the longer side lies in [100, 150] pixels, with their aspect ratio.
  ASSERT_EQ(teacher.sizes.size(), 6u);
  for (const auto & size : teacher.sizes)
  {
    EXPECT_GE(size[0], 100u);
    EXPECT_LE(size[0], 150u);
    EXPECT_NEAR(static_cast<double>(size[1]) / static_cast<double>(size[0]), 0.75, 0.02);
  }
  // Area averaging keeps the mean gray level.
  EXPECT_NEAR(pairs.fixed.mean().item<double>(), 127.5, 3.0);

  TranslatingTeacher again;
  const TrainingSample repeated = MakeDistillationPairs(
    sequences, [&](const ImageType * f, const ImageType * m) { return again(f, m); }, SmallPairs());
  EXPECT_TRUE(torch::equal(pairs.fixed, repeated.fixed));
  EXPECT_TRUE(torch::equal(pairs.moving, repeated.moving));
}

TEST(DistillationPairs, SequencesTooSmallOrShortAreRefused)
{
  TranslatingTeacher teacher;
  const auto registration = [&](const ImageType * f, const ImageType * m) { return teacher(f, m); };
  // 60 pixels high: below the 64-pixel crop at any scale.
  EXPECT_THROW(MakeDistillationPairs({ NoiseSequence(4, 160, 60) }, registration, SmallPairs()), std::invalid_argument);
  EXPECT_THROW(MakeDistillationPairs({ NoiseSequence(1, 160, 120) }, registration, SmallPairs()), std::invalid_argument);
  EXPECT_TRUE(teacher.sizes.empty());
}
