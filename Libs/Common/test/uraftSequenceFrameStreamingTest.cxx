#include "uraftSequenceFrameReader.h"
#include "uraftSequenceFrameWriter.h"
#include "uraftSequenceIO.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <unistd.h>

namespace
{

namespace fs = std::filesystem;
using namespace uraft;

fs::path
Folder(const std::string & name)
{
  const auto folder = fs::temp_directory_path() / ("uraftSequenceFrameStreamingTest_" + name + "_" +
                                                   std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

/** Four 9 x 6 frames on a rotated, anisotropic grid, with PLUS-like time stamps. */
ImageSequence
Sequence()
{
  ImageSequence sequence;
  for (int k = 0; k < 4; ++k)
  {
    auto frame = ImageType::New();
    frame->SetRegions(ImageType::SizeType{ { 9, 6 } });
    frame->SetSpacing(itk::Vector<double, 2>(std::array<double, 2>{ 0.3, 0.45 }.data()));
    ImageType::PointType origin;
    origin[0] = -12.5;
    origin[1] = 3.25;
    frame->SetOrigin(origin);
    ImageType::DirectionType direction;
    direction[0][0] = std::cos(0.5);
    direction[0][1] = -std::sin(0.5);
    direction[1][0] = std::sin(0.5);
    direction[1][1] = std::cos(0.5);
    frame->SetDirection(direction);
    frame->Allocate();
    for (unsigned i = 0; i < 54; ++i)
    {
      frame->GetBufferPointer()[i] = static_cast<float>(k) * 40.0f + 3.5f * static_cast<float>(i % 9) + static_cast<float>(i / 9);
    }
    sequence.frames.push_back(frame);
  }
  sequence.timestamps = { 345.627957123456, 345.7061, 345.863471, 346.0 };
  return sequence;
}

void
ExpectSameFrame(const ImageType * a, const ImageType * b, double tolerance)
{
  ASSERT_EQ(a->GetLargestPossibleRegion().GetSize(), b->GetLargestPossibleRegion().GetSize());
  for (unsigned i = 0; i < 2; ++i)
  {
    EXPECT_NEAR(a->GetSpacing()[i], b->GetSpacing()[i], 1e-9);
    EXPECT_NEAR(a->GetOrigin()[i], b->GetOrigin()[i], 1e-9);
    for (unsigned j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(a->GetDirection()[i][j], b->GetDirection()[i][j], 1e-9);
    }
  }
  const std::size_t pixels = a->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < pixels; ++i)
  {
    ASSERT_NEAR(a->GetBufferPointer()[i], b->GetBufferPointer()[i], tolerance) << "pixel " << i;
  }
}

} // namespace

TEST(SequenceFrameStreaming, FramesReadOneByOneAreThoseOfTheWholeSequence)
{
  const auto folder = Folder("read");
  const auto sequence = Sequence();
  WriteSequence(sequence, folder / "s.igs.mha");
  WriteSequence(sequence, folder / "bytes.igs.mha", /*asUInt8=*/true, /*compress=*/true);
  for (const auto * name : { "s.igs.mha", "bytes.igs.mha" })
  {
    const auto whole = ReadSequence(folder / name);
    const SequenceFrameReader reader(folder / name);
    ASSERT_EQ(reader.NumberOfFrames(), 4u);
    EXPECT_EQ(reader.IsUInt8(), whole.fromUInt8);
    EXPECT_EQ(reader.Timestamps(), whole.timestamps);
    for (std::size_t k = 0; k < 4; ++k)
    {
      ExpectSameFrame(reader.ReadFrame(k), whole.frames[k], 0.0);
    }
    EXPECT_THROW(reader.ReadFrame(4), std::out_of_range);
  }
  EXPECT_TRUE(SequenceFrameReader(folder / "s.igs.mha").ReadsFrameByFrame());
  EXPECT_FALSE(SequenceFrameReader(folder / "bytes.igs.mha").ReadsFrameByFrame()) << "compressed: read whole";
  EXPECT_EQ(SequenceFrameReader(folder / "s.igs.mha", 10.0).Timestamps().back(), 345.627957123456 + 0.3);
  fs::remove_all(folder);
}

TEST(SequenceFrameStreaming, FramesWrittenOneByOneMakeTheFileWriteSequenceMakes)
{
  const auto folder = Folder("write");
  const auto sequence = Sequence();
  for (const bool bytes : { false, true })
  {
    const auto path = folder / (bytes ? "bytes.igs.mha" : "s.igs.mha");
    {
      SequenceFrameWriter writer(path, sequence.frames.front(), sequence.timestamps, bytes);
      for (const auto & frame : sequence.frames)
      {
        writer.WriteFrame(frame);
        EXPECT_FALSE(fs::exists(path)) << "nothing at the path before Commit";
      }
      writer.Commit();
    }
    const auto read = ReadSequence(path);
    ASSERT_EQ(read.frames.size(), 4u);
    EXPECT_EQ(read.timestamps, sequence.timestamps);
    EXPECT_EQ(read.fromUInt8, bytes);
    for (std::size_t k = 0; k < 4; ++k)
    {
      ExpectSameFrame(read.frames[k], sequence.frames[k], bytes ? 0.5 : 0.0);
    }
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 2) << "no temporary left";
  fs::remove_all(folder);
}

TEST(SequenceFrameStreaming, AnUnfinishedWriterLeavesNothingAndBadInputIsRefused)
{
  const auto folder = Folder("bad");
  const auto sequence = Sequence();
  {
    SequenceFrameWriter writer(folder / "s.igs.mha", sequence.frames.front(), sequence.timestamps);
    writer.WriteFrame(sequence.frames[0]);
    EXPECT_THROW(writer.Commit(), std::logic_error);
  }
  EXPECT_TRUE(fs::is_empty(folder));
  EXPECT_THROW(SequenceFrameWriter(folder / "s.nrrd", sequence.frames.front(), sequence.timestamps), std::runtime_error);
  EXPECT_THROW(SequenceFrameWriter(folder / "absent" / "s.mha", sequence.frames.front(), sequence.timestamps),
               std::runtime_error);
  EXPECT_THROW(SequenceFrameReader(folder / "absent.mha"), std::runtime_error);
  std::ofstream(folder / "text.mha") << "not an image\n";
  EXPECT_THROW(SequenceFrameReader(folder / "text.mha"), std::runtime_error);
  fs::remove_all(folder);
}
