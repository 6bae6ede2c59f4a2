#include "uraftSequenceIO.h"
#include "uraftSequenceFrameReader.h"

#include <gtest/gtest.h>

namespace
{

namespace fs = std::filesystem;

fs::path
SharedRecording(const char * name)
{
  return fs::path(URAFT_SHARED_DATA_DIR) / name;
}

TEST(SequenceIOSharedData, ReadsPlusRecording)
{
  const fs::path path = SharedRecording("NwirePhantomFreehand.igs.mha");
  if (!fs::exists(path))
  {
    GTEST_SKIP() << "shared data not found: " << path;
  }
  const auto sequence = uraft::ReadSequence(path, 0.0, 2);
  ASSERT_EQ(sequence.frames.size(), 97u);
  ASSERT_EQ(sequence.timestamps.size(), 97u);
  EXPECT_DOUBLE_EQ(sequence.timestamps[0], 345.627957);
  EXPECT_DOUBLE_EQ(sequence.timestamps[1], 345.7061);
  for (std::size_t k = 1; k < sequence.timestamps.size(); ++k)
  {
    EXPECT_GT(sequence.timestamps[k], sequence.timestamps[k - 1]);
  }
  EXPECT_GT(sequence.FrameRate(), 1.0);
  EXPECT_LT(sequence.FrameRate(), 100.0);
  const auto * frame = sequence.frames[50].GetPointer();
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[0], 820u);
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[1], 616u);
  EXPECT_EQ(frame->GetSpacing()[0], 1.0);
  float maximum = 0.0f;
  const std::size_t pixels = frame->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t p = 0; p < pixels; ++p)
  {
    maximum = std::max(maximum, frame->GetBufferPointer()[p]);
  }
  EXPECT_GT(maximum, 0.0f);
  EXPECT_LE(maximum, 255.0f);
}

TEST(SequenceIOSharedData, ReadsEveryRecording)
{
  const fs::path folder(URAFT_SHARED_DATA_DIR);
  if (!fs::is_directory(folder))
  {
    GTEST_SKIP() << "shared data folder not found: " << folder;
  }
  int count = 0;
  for (const auto & entry : fs::directory_iterator(folder))
  {
    const std::string name = entry.path().filename().string();
    if (name.size() < 8 || name.substr(name.size() - 8) != ".igs.mha")
    {
      continue;
    }
    const auto sequence = uraft::ReadSequence(entry.path());
    EXPECT_GE(sequence.frames.size(), 1u) << name;
    EXPECT_EQ(sequence.frames.size(), sequence.timestamps.size()) << name;
    ++count;
  }
  if (count == 0)
  {
    GTEST_SKIP() << "no .igs.mha recording in " << folder;
  }
}

} // namespace

TEST(SequenceIOSharedData, StreamsAPlusRecordingFrameByFrame)
{
  const fs::path path = SharedRecording("NwirePhantomFreehand.igs.mha");
  if (!fs::exists(path))
  {
    GTEST_SKIP() << "shared data not found: " << path;
  }
  const auto whole = uraft::ReadSequence(path, 0.0, 2);
  const uraft::SequenceFrameReader reader(path);
  ASSERT_EQ(reader.NumberOfFrames(), whole.frames.size());
  EXPECT_TRUE(reader.ReadsFrameByFrame()) << "PLUS compressed this recording: it is read from an inflated copy";
  EXPECT_EQ(reader.Timestamps(), whole.timestamps);
  for (const std::size_t k : { std::size_t{ 0 }, std::size_t{ 50 }, whole.frames.size() - 1 })
  {
    const auto frame = reader.ReadFrame(k);
    const std::size_t pixels = frame->GetLargestPossibleRegion().GetNumberOfPixels();
    ASSERT_EQ(pixels, whole.frames[k]->GetLargestPossibleRegion().GetNumberOfPixels());
    EXPECT_TRUE(std::equal(frame->GetBufferPointer(), frame->GetBufferPointer() + pixels,
                           whole.frames[k]->GetBufferPointer()))
      << "frame " << k;
  }
}
