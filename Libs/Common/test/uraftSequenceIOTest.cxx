#include "uraftSequenceIO.h"

#include "itkImageFileWriter.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <fstream>
#include <string>

namespace
{

namespace fs = std::filesystem;

class SequenceIOTest : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_Folder = fs::temp_directory_path() / ("uraftSequenceIOTest_" + std::string(info->name()));
    fs::remove_all(m_Folder);
    fs::create_directories(m_Folder);
  }
  void
  TearDown() override
  {
    std::error_code error;
    fs::remove_all(m_Folder, error);
  }
  fs::path m_Folder;
};

uraft::ImageType::Pointer
MakeFrame(unsigned width, unsigned height, float offset)
{
  auto image = uraft::ImageType::New();
  uraft::ImageType::SizeType size = { { width, height } };
  image->SetRegions(size);
  uraft::ImageType::SpacingType spacing;
  spacing[0] = 0.3;
  spacing[1] = 0.45;
  image->SetSpacing(spacing);
  uraft::ImageType::PointType origin;
  origin[0] = -12.5;
  origin[1] = 3.25;
  image->SetOrigin(origin);
  const double angle = 0.5;
  uraft::ImageType::DirectionType direction;
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  image->SetDirection(direction);
  image->Allocate();
  for (unsigned y = 0; y < height; ++y)
  {
    for (unsigned x = 0; x < width; ++x)
    {
      image->GetBufferPointer()[y * width + x] = offset + 1.5f * static_cast<float>(x) + 7.0f * static_cast<float>(y);
    }
  }
  return image;
}

uraft::ImageSequence
MakeSequence()
{
  uraft::ImageSequence sequence;
  for (int k = 0; k < 3; ++k)
  {
    sequence.frames.push_back(MakeFrame(7, 5, 10.0f * static_cast<float>(k) + 0.25f));
  }
  sequence.timestamps = { 345.627957123456, 345.7061, 345.863471 };
  return sequence;
}

void
ExpectSameGeometry(const uraft::ImageType * a, const uraft::ImageType * b)
{
  EXPECT_EQ(a->GetLargestPossibleRegion().GetSize(), b->GetLargestPossibleRegion().GetSize());
  for (unsigned i = 0; i < 2; ++i)
  {
    EXPECT_NEAR(a->GetSpacing()[i], b->GetSpacing()[i], 1e-9);
    EXPECT_NEAR(a->GetOrigin()[i], b->GetOrigin()[i], 1e-9);
    for (unsigned j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(a->GetDirection()[i][j], b->GetDirection()[i][j], 1e-9);
    }
  }
}

TEST_F(SequenceIOTest, MetaImageRoundTripKeepsGeometryValuesAndTimestamps)
{
  const auto sequence = MakeSequence();
  const fs::path path = m_Folder / "sequence.igs.mha";
  uraft::WriteSequence(sequence, path);
  const auto read = uraft::ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 3u);
  ASSERT_EQ(read.timestamps.size(), 3u);
  EXPECT_FALSE(read.fromUInt8);
  for (std::size_t k = 0; k < 3; ++k)
  {
    EXPECT_EQ(read.timestamps[k], sequence.timestamps[k]) << "frame " << k;
    ExpectSameGeometry(read.frames[k], sequence.frames[k]);
    const std::size_t pixels = read.frames[k]->GetLargestPossibleRegion().GetNumberOfPixels();
    for (std::size_t p = 0; p < pixels; ++p)
    {
      ASSERT_EQ(read.frames[k]->GetBufferPointer()[p], sequence.frames[k]->GetBufferPointer()[p]);
    }
  }
  // The header carries PLUS-style lines.
  std::ifstream file(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Seq_Frame0002_Timestamp = 345.863471"), std::string::npos);
  EXPECT_NE(text.find("NDims = 3"), std::string::npos);
}

TEST_F(SequenceIOTest, UInt8RoundTripRoundsAndClamps)
{
  auto sequence = MakeSequence();
  sequence.frames[0]->GetBufferPointer()[0] = -20.0f;
  sequence.frames[0]->GetBufferPointer()[1] = 300.0f;
  sequence.frames[0]->GetBufferPointer()[2] = 41.6f;
  const fs::path path = m_Folder / "bytes.mha";
  uraft::WriteSequence(sequence, path, true);
  std::ifstream file(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("ElementType = MET_UCHAR"), std::string::npos);
  const auto read = uraft::ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 3u);
  EXPECT_TRUE(read.fromUInt8); // read as bytes, converted frame by frame
  EXPECT_EQ(read.frames[0]->GetBufferPointer()[0], 0.0f);
  EXPECT_EQ(read.frames[0]->GetBufferPointer()[1], 255.0f);
  EXPECT_EQ(read.frames[0]->GetBufferPointer()[2], 42.0f);
  ExpectSameGeometry(read.frames[2], sequence.frames[2]);
  EXPECT_EQ(read.timestamps, sequence.timestamps);
}

TEST_F(SequenceIOTest, NrrdRoundTripKeepsTimestamps)
{
  const auto sequence = MakeSequence();
  const fs::path path = m_Folder / "sequence.nrrd";
  uraft::WriteSequence(sequence, path);
  const auto read = uraft::ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 3u);
  EXPECT_EQ(read.timestamps, sequence.timestamps);
  ExpectSameGeometry(read.frames[1], sequence.frames[1]);
}

TEST_F(SequenceIOTest, FrameRateOverridesFileTiming)
{
  const fs::path path = m_Folder / "sequence.mha";
  uraft::WriteSequence(MakeSequence(), path);
  const auto read = uraft::ReadSequence(path, 20.0);
  ASSERT_EQ(read.timestamps.size(), 3u);
  EXPECT_NEAR(read.timestamps[1] - read.timestamps[0], 0.05, 1e-12);
  EXPECT_NEAR(read.timestamps[2] - read.timestamps[1], 0.05, 1e-12);
  EXPECT_NEAR(read.FrameRate(), 20.0, 1e-9);
}

TEST_F(SequenceIOTest, PlainVolumeUsesThirdSpacingAsFrameInterval)
{
  auto volume = uraft::SequenceImageType::New();
  uraft::SequenceImageType::SizeType size = { { 6, 4, 5 } };
  volume->SetRegions(size);
  uraft::SequenceImageType::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 0.25;
  spacing[2] = 0.125;
  volume->SetSpacing(spacing);
  volume->Allocate();
  volume->FillBuffer(3.0f);
  const fs::path path = m_Folder / "volume.nii.gz";
  auto writer = itk::ImageFileWriter<uraft::SequenceImageType>::New();
  writer->SetInput(volume);
  writer->SetFileName(path.string());
  writer->Update();

  const auto read = uraft::ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k)
  {
    EXPECT_NEAR(read.timestamps[k], 0.125 * static_cast<double>(k), 1e-9);
  }
  EXPECT_NEAR(read.FrameRate(), 8.0, 1e-6);
  EXPECT_NEAR(read.frames[0]->GetSpacing()[0], 0.5, 1e-9);
  EXPECT_NEAR(read.frames[0]->GetSpacing()[1], 0.25, 1e-9);
  EXPECT_EQ(read.frames[4]->GetLargestPossibleRegion().GetSize()[0], 6u);
}

TEST_F(SequenceIOTest, TooFewFramesThrows)
{
  uraft::ImageSequence single;
  single.frames.push_back(MakeFrame(4, 4, 0.0f));
  single.timestamps = { 1.0 };
  const fs::path path = m_Folder / "single.mha";
  uraft::WriteSequence(single, path);
  EXPECT_EQ(uraft::ReadSequence(path).frames.size(), 1u);
  EXPECT_THROW(uraft::ReadSequence(path, 0.0, 2), std::runtime_error);
}

TEST_F(SequenceIOTest, MissingOrInvalidFileThrows)
{
  EXPECT_THROW(uraft::ReadSequence(m_Folder / "absent.mha"), std::runtime_error);
  const fs::path text = m_Folder / "garbage.mha";
  std::ofstream(text) << "not an image\n";
  EXPECT_THROW(uraft::ReadSequence(text), std::runtime_error);
  EXPECT_THROW(uraft::ReadSequence(m_Folder / "absent.avi"), std::runtime_error);
}

TEST_F(SequenceIOTest, ReadsAviWrittenByOpenCV)
{
  const fs::path path = m_Folder / "cine.avi";
  const int width = 64;
  const int height = 48;
  {
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 12.5, cv::Size(width, height),
                           true);
    ASSERT_TRUE(writer.isOpened());
    for (int k = 0; k < 4; ++k)
    {
      cv::Mat frame(height, width, CV_8UC3);
      for (int y = 0; y < height; ++y)
      {
        for (int x = 0; x < width; ++x)
        {
          const auto value = static_cast<unsigned char>(std::min(255, 2 * x + y + 20 * k));
          frame.at<cv::Vec3b>(y, x) = cv::Vec3b(value, value, value);
        }
      }
      writer.write(frame);
    }
  }
  const auto read = uraft::ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 4u);
  EXPECT_NEAR(read.FrameRate(), 12.5, 1e-6);
  const auto * frame = read.frames[2].GetPointer();
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[0], static_cast<unsigned>(width));
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[1], static_cast<unsigned>(height));
  EXPECT_EQ(frame->GetSpacing()[0], 1.0);
  EXPECT_EQ(frame->GetSpacing()[1], 1.0);
  double error = 0.0;
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      error += std::abs(frame->GetBufferPointer()[y * width + x] - static_cast<float>(std::min(255, 2 * x + y + 40)));
    }
  }
  EXPECT_LT(error / (width * height), 3.0); // MJPG is lossy
  EXPECT_EQ(uraft::ReadSequence(path, 30.0).FrameRate(), 30.0);
}

TEST_F(SequenceIOTest, WritesAndReadsAvi)
{
  uraft::ImageSequence sequence;
  for (int k = 0; k < 3; ++k)
  {
    sequence.frames.push_back(MakeFrame(32, 24, 20.0f * static_cast<float>(k)));
    sequence.timestamps.push_back(0.1 * k);
  }
  const fs::path path = m_Folder / "written.avi";
  uraft::WriteSequence(sequence, path);
  const auto read = uraft::ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 3u);
  EXPECT_NEAR(read.FrameRate(), 10.0, 1e-6);
}

TEST_F(SequenceIOTest, ReadsPlusNrrdWithListAxis)
{
  // A PLUS-style .igs.nrrd: the frame axis has kind "list".
  const fs::path path = m_Folder / "plus.igs.nrrd";
  {
    std::ofstream file(path, std::ios::binary);
    file << "NRRD0004\ntype: uint8\ndimension: 3\nspace dimension: 2\nsizes: 3 2 4\n"
            "space directions: (0.5,0) (0,0.25) none\nkinds: domain domain list\nendian: little\n"
            "encoding: raw\nspace origin: (1,2)\n"
            "Seq_Frame0000_Timestamp:=1.5\nSeq_Frame0001_Timestamp:=1.6\nSeq_Frame0002_Timestamp:=1.7\n"
            "Seq_Frame0003_Timestamp:=1.8\n\n";
    for (int k = 0; k < 4; ++k)
    {
      for (int p = 0; p < 6; ++p)
      {
        file.put(static_cast<char>(10 * k + p));
      }
    }
  }
  const auto read = uraft::ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 4u);
  EXPECT_EQ(read.timestamps[3], 1.8);
  const auto * frame = read.frames[2].GetPointer();
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[0], 3u);
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[1], 2u);
  EXPECT_NEAR(frame->GetSpacing()[0], 0.5, 1e-9);
  EXPECT_NEAR(frame->GetSpacing()[1], 0.25, 1e-9);
  EXPECT_NEAR(frame->GetOrigin()[0], 1.0, 1e-9);
  EXPECT_NEAR(frame->GetOrigin()[1], 2.0, 1e-9);
  EXPECT_EQ(frame->GetBufferPointer()[4], 24.0f);
}

TEST_F(SequenceIOTest, DisplacementFieldSequenceRoundTrip)
{
  uraft::DisplacementFieldSequence sequence;
  for (int k = 0; k < 3; ++k)
  {
    const auto frame = MakeFrame(5, 4, 0.0f);
    auto field = uraft::DisplacementFieldType::New();
    field->CopyInformation(frame);
    field->SetRegions(frame->GetLargestPossibleRegion());
    field->Allocate();
    for (std::size_t p = 0; p < 20; ++p)
    {
      field->GetBufferPointer()[p][0] = 0.1f * static_cast<float>(p) + static_cast<float>(k);
      field->GetBufferPointer()[p][1] = -0.2f * static_cast<float>(p);
    }
    sequence.fields.push_back(field);
    sequence.timestamps.push_back(0.125 * k + 3.0);
  }
  const fs::path path = m_Folder / "fields.mha";
  uraft::WriteDisplacementFieldSequence(sequence, path);
  const auto read = uraft::ReadDisplacementFieldSequence(path);
  ASSERT_EQ(read.fields.size(), 3u);
  EXPECT_EQ(read.timestamps, sequence.timestamps);
  for (std::size_t k = 0; k < 3; ++k)
  {
    EXPECT_EQ(read.fields[k]->GetLargestPossibleRegion().GetSize(), sequence.fields[k]->GetLargestPossibleRegion().GetSize());
    EXPECT_NEAR(read.fields[k]->GetOrigin()[0], -12.5, 1e-9);
    EXPECT_NEAR(read.fields[k]->GetDirection()[1][0], std::sin(0.5), 1e-9);
    for (std::size_t p = 0; p < 20; ++p)
    {
      ASSERT_EQ(read.fields[k]->GetBufferPointer()[p], sequence.fields[k]->GetBufferPointer()[p]);
    }
  }
}

TEST(ImageSequence, FrameRateIsFromMedianInterval)
{
  uraft::ImageSequence sequence;
  EXPECT_EQ(sequence.FrameRate(), 0.0);
  sequence.timestamps = { 0.0, 0.1, 0.2, 0.5, 0.6 };
  EXPECT_NEAR(sequence.FrameRate(), 10.0, 1e-9);
  sequence.timestamps = { 0.0, 0.1, 0.3, 0.4 };
  EXPECT_NEAR(sequence.FrameRate(), 10.0, 1e-9);
  sequence.timestamps = { 2.0, 2.0 };
  EXPECT_EQ(sequence.FrameRate(), 0.0);
}

TEST(SequenceStacking, StackAndUnstackAreInverse)
{
  const auto sequence = MakeSequence();
  const auto stack = uraft::StackFrames(sequence);
  EXPECT_EQ(stack->GetLargestPossibleRegion().GetSize()[2], 3u);
  EXPECT_NEAR(stack->GetSpacing()[2], (345.863471 - 345.627957123456) / 2.0, 1e-9);
  const auto back = uraft::UnstackFrames(stack, sequence.timestamps);
  ASSERT_EQ(back.frames.size(), 3u);
  ExpectSameGeometry(back.frames[1], sequence.frames[1]);
  EXPECT_EQ(back.frames[1]->GetBufferPointer()[9], sequence.frames[1]->GetBufferPointer()[9]);
  EXPECT_THROW(uraft::UnstackFrames(stack, { 1.0 }), std::invalid_argument);
  uraft::ImageSequence mismatched = sequence;
  mismatched.frames[1] = MakeFrame(3, 3, 0.0f);
  EXPECT_THROW(uraft::StackFrames(mismatched), std::invalid_argument);
}

} // namespace
