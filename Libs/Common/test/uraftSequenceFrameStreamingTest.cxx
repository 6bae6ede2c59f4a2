#include "uraftSequenceFrameReader.h"
#include "uraftSequenceFrameWriter.h"
#include "uraftImageIO.h"
#include "uraftSequenceIO.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iterator>
#include <string>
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
  WriteSequence(sequence, folder / "raw-bytes.igs.mha", /*asUInt8=*/true, /*compress=*/false);
  WriteSequence(sequence, folder / "detached.mhd"); // data in a .raw beside it: read through ITK
  for (const auto * name : { "s.igs.mha", "bytes.igs.mha", "raw-bytes.igs.mha", "detached.mhd" })
  {
    SCOPED_TRACE(name);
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
  EXPECT_TRUE(SequenceFrameReader(folder / "bytes.igs.mha").ReadsFrameByFrame()) << "compressed: inflated to a copy";
  EXPECT_EQ(SequenceFrameReader(folder / "s.igs.mha", 10.0).Timestamps().back(), 345.627957123456 + 0.3);
  fs::remove_all(folder);
}

TEST(SequenceFrameStreaming, AFileCutShortUnderTheReaderGivesAnErrorForTheFramesItLost)
{
  const auto folder = Folder("cut");
  const auto sequence = Sequence();
  const auto path = folder / "s.igs.mha";
  WriteSequence(sequence, path);
  const SequenceFrameReader reader(path);
  fs::resize_file(path, fs::file_size(path) - 54 * sizeof(float) / 2); // half of the last frame
  ExpectSameFrame(reader.ReadFrame(2), sequence.frames[2], 0.0);
  try
  {
    reader.ReadFrame(3);
    FAIL() << "the lost frame was read";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("frame 3"), std::string::npos) << error.what();
  }
  fs::remove_all(folder);
}

/** TMPDIR for one scope. */
class TemporaryFolderScope
{
public:
  explicit TemporaryFolderScope(const fs::path & folder)
  {
    const char * previous = std::getenv("TMPDIR");
    m_Previous = previous ? previous : "";
    fs::create_directories(folder);
    ::setenv("TMPDIR", folder.c_str(), 1);
  }
  ~TemporaryFolderScope() { m_Previous.empty() ? ::unsetenv("TMPDIR") : ::setenv("TMPDIR", m_Previous.c_str(), 1); }

private:
  std::string m_Previous;
};

TEST(SequenceFrameStreaming, ACompressedSequenceIsInflatedToACopyRemovedWithTheReader)
{
  const auto folder = Folder("inflate");
  const auto sequence = Sequence();
  WriteSequence(sequence, folder / "bytes.igs.mha", /*asUInt8=*/true, /*compress=*/true);
  const auto whole = ReadSequence(folder / "bytes.igs.mha");
  const fs::path temporary = folder / "tmp";
  const TemporaryFolderScope scope(temporary);
  {
    const SequenceFrameReader reader(folder / "bytes.igs.mha");
    EXPECT_TRUE(reader.ReadsFrameByFrame());
    EXPECT_FALSE(fs::is_empty(temporary)) << "no inflated copy";
    for (const std::size_t k : { 3u, 0u, 2u })
    {
      ExpectSameFrame(reader.ReadFrame(k), whole.frames[k], 0.0);
    }
  }
  EXPECT_TRUE(fs::is_empty(temporary)) << "the inflated copy outlived its reader";

  // Compressed data cut short, or corrupted: a one-line error, and no copy left behind.
  std::ifstream in(folder / "bytes.igs.mha", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t data = bytes.find("ElementDataFile = LOCAL\n") + 24;
  std::ofstream(folder / "cut.igs.mha", std::ios::binary) << bytes.substr(0, data + (bytes.size() - data) / 2);
  std::string corrupt = bytes;
  for (std::size_t i = data + 2; i < corrupt.size(); i += 3)
  {
    corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  }
  std::ofstream(folder / "corrupt.igs.mha", std::ios::binary) << corrupt;
  for (const auto * name : { "cut.igs.mha", "corrupt.igs.mha" })
  {
    try
    {
      const SequenceFrameReader reader(folder / name);
      ADD_FAILURE() << name << " was read";
    }
    catch (const std::runtime_error & error)
    {
      const std::string message = error.what();
      EXPECT_NE(message.find(name), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
    EXPECT_TRUE(fs::is_empty(temporary)) << name << ": a copy was left behind";
  }
  fs::remove_all(folder);
}

TEST(SequenceFrameStreaming, FramesWrittenOneByOneInAnyOrderMakeTheFileWriteSequenceMakes)
{
  const auto folder = Folder("write");
  const auto sequence = Sequence();
  for (const bool bytes : { false, true })
  {
    const auto path = folder / (bytes ? "bytes.igs.mha" : "s.igs.mha");
    {
      SequenceFrameWriter writer(path, sequence.frames.front(), sequence.timestamps,
                                 bytes ? SequenceFrameWriter::Pixel::UInt8 : SequenceFrameWriter::Pixel::Float);
      for (const std::size_t k : { 2, 0, 3, 1 }) // as a compensation's parallel runs finish them
      {
        writer.WriteFrame(k, sequence.frames[k]);
        EXPECT_FALSE(fs::exists(path)) << "nothing at the path before Commit";
      }
      EXPECT_THROW(writer.WriteFrame(1, sequence.frames[1]), std::logic_error) << "twice";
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

TEST(SequenceFrameStreaming, FieldsWrittenOneByOneMakeTheFileWriteDisplacementFieldSequenceMakes)
{
  const auto folder = Folder("fields");
  const auto sequence = Sequence();
  DisplacementFieldSequence fields;
  fields.timestamps = sequence.timestamps;
  for (std::size_t k = 0; k < sequence.frames.size(); ++k)
  {
    auto field = DisplacementFieldType::New();
    field->CopyInformation(sequence.frames[k]);
    field->SetRegions(sequence.frames[k]->GetLargestPossibleRegion());
    field->Allocate();
    VectorType u;
    u[0] = 0.25f * static_cast<float>(k);
    u[1] = -1.5f;
    field->FillBuffer(u);
    fields.fields.push_back(field);
  }
  const auto path = folder / "fields.mha";
  {
    SequenceFrameWriter writer(path, sequence.frames.front(), sequence.timestamps,
                               SequenceFrameWriter::Pixel::Displacement);
    EXPECT_THROW(writer.WriteFrame(0, sequence.frames[0]), std::logic_error) << "a scalar frame";
    for (const std::size_t k : { 3, 1, 0, 2 })
    {
      writer.WriteField(k, fields.fields[k]);
    }
    writer.Commit();
  }
  const auto read = ReadDisplacementFieldSequence(path);
  ASSERT_EQ(read.fields.size(), 4u);
  EXPECT_EQ(read.timestamps, sequence.timestamps);
  for (std::size_t k = 0; k < 4; ++k)
  {
    EXPECT_TRUE(SameGrid(read.fields[k], sequence.frames[k]));
    EXPECT_EQ(read.fields[k]->GetPixel({ { 1, 2 } }), fields.fields[k]->GetPixel({ { 1, 2 } }));
  }
  fs::remove_all(folder);
}

TEST(SequenceFrameStreaming, AnUnfinishedWriterLeavesNothingAndBadInputIsRefused)
{
  const auto folder = Folder("bad");
  const auto sequence = Sequence();
  {
    SequenceFrameWriter writer(folder / "s.igs.mha", sequence.frames.front(), sequence.timestamps);
    writer.WriteFrame(0, sequence.frames[0]);
    EXPECT_THROW(writer.Commit(), std::logic_error);
    EXPECT_THROW(writer.WriteFrame(4, sequence.frames[0]), std::out_of_range);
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
