// The file formats a user may hand to the modules, written and read back through the project's I/O:
// single 2-D images (ReadImage/WriteImage), 2D+t sequences (ReadSequence/WriteSequence) as PLUS sequence files,
// plain volumes, cine videos and DICOM multi-frame ultrasound, and displacement fields in the forms of
// Docs/DisplacementFields.md.

#include "uraftImageIO.h"
#include "uraftSequenceIO.h"

#include "itkGDCMImageIO.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkMetaDataObject.h"
#include "itkNrrdImageIO.h"

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <fstream>
#include <random>

namespace
{

namespace fs = std::filesystem;
using namespace uraft;

class FormatTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    m_Folder = fs::path(URAFT_BINARY_DIR) / "Testing" / "Temporary" / "Formats" / name;
    fs::remove_all(m_Folder);
    fs::create_directories(m_Folder);
  }
  void TearDown() override
  {
    if (!HasFailure())
    {
      fs::remove_all(m_Folder);
    }
  }
  /** Entries of the test folder whose names start with '.' (partial outputs left behind). */
  std::vector<std::string> HiddenEntries() const
  {
    std::vector<std::string> hidden;
    for (const auto & entry : fs::directory_iterator(m_Folder))
    {
      if (entry.path().filename().string().front() == '.')
      {
        hidden.push_back(entry.path().filename().string());
      }
    }
    return hidden;
  }
  fs::path m_Folder;
};

/** A smooth image with speckle in [10, 240], on a rotated, anisotropic grid with an offset origin. */
ImageType::Pointer MakeImage(unsigned nx, unsigned ny, unsigned seed = 1, bool rotated = true)
{
  auto image = ImageType::New();
  ImageType::SizeType size = { { nx, ny } };
  image->SetRegions(size);
  const double spacing[2] = { 0.3, 0.45 };
  image->SetSpacing(spacing);
  const double origin[2] = { -12.5, 3.25 };
  image->SetOrigin(origin);
  ImageType::DirectionType direction;
  const double angle = rotated ? 0.5 : 0.0;
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  image->SetDirection(direction);
  image->Allocate();
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> noise(-10.0f, 10.0f);
  float * pixels = image->GetBufferPointer();
  for (unsigned y = 0; y < ny; ++y)
  {
    for (unsigned x = 0; x < nx; ++x)
    {
      pixels[y * nx + x] = 125.0f + 100.0f * std::sin(0.15f * x + 0.1f * seed) * std::cos(0.12f * y) + noise(random);
    }
  }
  return image;
}

ImageType::Pointer Rounded(const ImageType * image)
{
  auto copy = MakeImage(image->GetLargestPossibleRegion().GetSize()[0], image->GetLargestPossibleRegion().GetSize()[1]);
  copy->CopyInformation(image);
  const size_t count = image->GetLargestPossibleRegion().GetNumberOfPixels();
  for (size_t i = 0; i < count; ++i)
  {
    copy->GetBufferPointer()[i] = std::round(std::clamp(image->GetBufferPointer()[i], 0.0f, 255.0f));
  }
  return copy;
}

double MeanAbsoluteDifference(const ImageType * a, const ImageType * b)
{
  const size_t count = a->GetLargestPossibleRegion().GetNumberOfPixels();
  double sum = 0.0;
  for (size_t i = 0; i < count; ++i)
  {
    sum += std::abs(double(a->GetBufferPointer()[i]) - double(b->GetBufferPointer()[i]));
  }
  return sum / double(count);
}

void ExpectSameGeometry(const itk::ImageBase<2> * expected, const itk::ImageBase<2> * actual, double tolerance = 1e-5)
{
  ASSERT_EQ(actual->GetLargestPossibleRegion().GetSize(), expected->GetLargestPossibleRegion().GetSize());
  for (unsigned i = 0; i < 2; ++i)
  {
    EXPECT_NEAR(actual->GetSpacing()[i], expected->GetSpacing()[i], tolerance) << "spacing " << i;
    EXPECT_NEAR(actual->GetOrigin()[i], expected->GetOrigin()[i], tolerance) << "origin " << i;
    for (unsigned j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(actual->GetDirection()[i][j], expected->GetDirection()[i][j], tolerance) << "direction " << i << j;
    }
  }
}

// ---- Single images

/** Formats that hold float pixels and the full 2-D geometry. */
class FloatImageFormat
  : public FormatTest
  , public ::testing::WithParamInterface<const char *>
{};

TEST_P(FloatImageFormat, KeepsPixelsAndGeometry)
{
  const ImageType::Pointer image = MakeImage(23, 17);
  const fs::path path = m_Folder / (std::string("image") + GetParam());
  uraft::WriteImage(image, path);
  EXPECT_TRUE(HiddenEntries().empty());
  const ImageType::Pointer read = ReadImage(path);
  ExpectSameGeometry(image, read);
  EXPECT_EQ(MeanAbsoluteDifference(image, read), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Formats, FloatImageFormat, ::testing::Values(".mha", ".mhd", ".nrrd", ".nii", ".nii.gz"),
                         [](const auto & info) {
                           std::string name = info.param + 1;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST_F(FormatTest, MetaImageHeaderWithSeparateDataFile)
{
  uraft::WriteImage(MakeImage(12, 9), m_Folder / "image.mhd");
  EXPECT_TRUE(fs::exists(m_Folder / "image.mhd"));
  EXPECT_TRUE(fs::exists(m_Folder / "image.zraw") || fs::exists(m_Folder / "image.raw"));
  EXPECT_TRUE(HiddenEntries().empty());
}

TEST_F(FormatTest, PngKeepsEightBitValuesAndSpacing)
{
  const ImageType::Pointer image = MakeImage(31, 20, 2, false);
  uraft::WriteImage(image, m_Folder / "image.png");
  const ImageType::Pointer read = ReadImage(m_Folder / "image.png");
  ASSERT_EQ(read->GetLargestPossibleRegion().GetSize(), image->GetLargestPossibleRegion().GetSize());
  EXPECT_EQ(MeanAbsoluteDifference(Rounded(image), read), 0.0);
  // PNG stores no origin or direction; its pHYs chunk holds the pixel size (whole pixels per metre).
  for (unsigned i = 0; i < 2; ++i)
  {
    EXPECT_NEAR(read->GetSpacing()[i], image->GetSpacing()[i], 1e-3) << "spacing " << i;
    EXPECT_EQ(read->GetOrigin()[i], 0.0);
  }
}

TEST_F(FormatTest, JpegKeepsEightBitValuesApproximately)
{
  const ImageType::Pointer image = MakeImage(32, 24, 3, false);
  uraft::WriteImage(image, m_Folder / "image.jpg");
  const ImageType::Pointer read = ReadImage(m_Folder / "image.jpg");
  ASSERT_EQ(read->GetLargestPossibleRegion().GetSize(), image->GetLargestPossibleRegion().GetSize());
  EXPECT_LT(MeanAbsoluteDifference(Rounded(image), read), 6.0); // lossy
  EXPECT_TRUE(HiddenEntries().empty());
}

TEST_F(FormatTest, SingleSliceVolumeIsAnImage)
{
  using Volume = itk::Image<float, 3>;
  auto volume = Volume::New();
  Volume::SizeType size = { { 9, 7, 1 } };
  volume->SetRegions(size);
  const double spacing[3] = { 0.5, 0.25, 2.0 };
  volume->SetSpacing(spacing);
  volume->Allocate();
  volume->FillBuffer(42.0f);
  for (const char * extension : { ".mha", ".nrrd", ".nii.gz" })
  {
    SCOPED_TRACE(extension);
    const fs::path path = m_Folder / (std::string("slice") + extension);
    itk::WriteImage(volume, path.string());
    const ImageType::Pointer read = ReadImage(path);
    EXPECT_EQ(read->GetLargestPossibleRegion().GetSize()[0], 9u);
    EXPECT_EQ(read->GetLargestPossibleRegion().GetSize()[1], 7u);
    EXPECT_DOUBLE_EQ(read->GetSpacing()[1], 0.25);
    EXPECT_EQ(read->GetBufferPointer()[5], 42.0f);
  }
}

TEST_F(FormatTest, VolumeIsNotAnImage)
{
  ImageSequence sequence;
  for (unsigned k = 0; k < 3; ++k)
  {
    sequence.frames.push_back(MakeImage(8, 6, k));
    sequence.timestamps.push_back(k);
  }
  for (const char * extension : { ".mha", ".nrrd" })
  {
    const fs::path path = m_Folder / (std::string("volume") + extension);
    WriteSequence(sequence, path);
    EXPECT_THROW(ReadImage(path), std::runtime_error) << extension;
  }
}

// ---- Sequences

ImageSequence MakeSequence(unsigned frames, unsigned nx, unsigned ny, bool irregular = true, bool rotated = true)
{
  ImageSequence sequence;
  double time = 12.25;
  for (unsigned k = 0; k < frames; ++k)
  {
    sequence.frames.push_back(MakeImage(nx, ny, k + 1, rotated));
    sequence.timestamps.push_back(time);
    time += irregular ? 0.1 + 0.01 * (k % 3) : 0.1;
  }
  return sequence;
}

void ExpectSameSequence(const ImageSequence & expected, const ImageSequence & read, double valueTolerance,
                        bool timestamps = true, bool geometry = true)
{
  ASSERT_EQ(read.frames.size(), expected.frames.size());
  ASSERT_EQ(read.timestamps.size(), expected.frames.size());
  for (size_t k = 0; k < expected.frames.size(); ++k)
  {
    SCOPED_TRACE("frame " + std::to_string(k));
    if (geometry)
    {
      ExpectSameGeometry(expected.frames[k], read.frames[k]);
    }
    else
    {
      ASSERT_EQ(read.frames[k]->GetLargestPossibleRegion().GetSize(),
                expected.frames[k]->GetLargestPossibleRegion().GetSize());
    }
    EXPECT_LE(MeanAbsoluteDifference(expected.frames[k], read.frames[k]), valueTolerance);
    if (timestamps)
    {
      EXPECT_DOUBLE_EQ(read.timestamps[k], expected.timestamps[k]);
    }
  }
}

class SequenceFormat
  : public FormatTest
  , public ::testing::WithParamInterface<const char *>
{};

TEST_P(SequenceFormat, FloatRoundTripKeepsTimestampsAndGeometry)
{
  const ImageSequence sequence = MakeSequence(5, 21, 13);
  const fs::path path = m_Folder / (std::string("sequence") + GetParam());
  WriteSequence(sequence, path);
  EXPECT_TRUE(HiddenEntries().empty());
  ExpectSameSequence(sequence, ReadSequence(path), 0.0);
}

TEST_P(SequenceFormat, EightBitRoundTrip)
{
  const ImageSequence sequence = MakeSequence(4, 16, 11);
  const fs::path path = m_Folder / (std::string("sequence") + GetParam());
  WriteSequence(sequence, path, true);
  ImageSequence rounded = sequence;
  for (auto & frame : rounded.frames)
  {
    frame = Rounded(frame);
  }
  ExpectSameSequence(rounded, ReadSequence(path), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Formats, SequenceFormat, ::testing::Values(".igs.mha", ".igs.nrrd", ".mha", ".nrrd"),
                         [](const auto & info) {
                           std::string name = info.param + 1;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST_F(FormatTest, PlainVolumeFrameIntervalIsTheThirdSpacing)
{
  using Volume = itk::Image<unsigned char, 3>;
  auto volume = Volume::New();
  Volume::SizeType size = { { 10, 8, 6 } };
  volume->SetRegions(size);
  const double spacing[3] = { 0.2, 0.3, 0.05 };
  volume->SetSpacing(spacing);
  volume->Allocate();
  for (size_t i = 0; i < 10 * 8 * 6; ++i)
  {
    volume->GetBufferPointer()[i] = static_cast<unsigned char>(i % 251);
  }
  for (const char * extension : { ".mha", ".nrrd", ".nii.gz" })
  {
    SCOPED_TRACE(extension);
    const fs::path path = m_Folder / (std::string("volume") + extension);
    itk::WriteImage(volume, path.string());
    const ImageSequence read = ReadSequence(path);
    ASSERT_EQ(read.frames.size(), 6u);
    EXPECT_NEAR(read.FrameRate(), 20.0, 1e-4);
    EXPECT_NEAR(read.timestamps[5], 0.25, 1e-7); // NIfTI stores single-precision spacing
    EXPECT_NEAR(read.frames[2]->GetSpacing()[1], 0.3, 1e-7);
    EXPECT_EQ(read.frames[2]->GetBufferPointer()[3], float((2 * 80 + 3) % 251));
  }
}

TEST_F(FormatTest, PlusSequenceMetafileAsPlusWritesIt)
{
  // A header as the PLUS toolkit writes it: list kind on the frame axis, image status and transforms per frame.
  const fs::path path = m_Folder / "plus.igs.mha";
  {
    std::ofstream out(path, std::ios::binary);
    out << "ObjectType = Image\nNDims = 3\nAnatomicalOrientation = RAI\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
           "CenterOfRotation = 0 0 0\nCompressedData = False\nDimSize = 4 3 2\nElementNumberOfChannels = 1\n"
           "ElementSpacing = 0.5 0.5 1\nElementType = MET_UCHAR\nKinds = domain domain list\n"
           "Offset = 0 0 0\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nUltrasoundImageOrientation = MF\n"
           "UltrasoundImageType = BRIGHTNESS\n"
           "Seq_Frame0000_FrameNumber = 0\nSeq_Frame0000_ImageStatus = OK\nSeq_Frame0000_Timestamp = 100.5\n"
           "Seq_Frame0000_ProbeToTrackerTransform = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"
           "Seq_Frame0001_FrameNumber = 1\nSeq_Frame0001_ImageStatus = OK\nSeq_Frame0001_Timestamp = 100.55\n"
           "Seq_Frame0001_ProbeToTrackerTransform = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"
           "ElementDataFile = LOCAL\n";
    for (int i = 0; i < 24; ++i)
    {
      out.put(static_cast<char>(i * 10));
    }
  }
  const ImageSequence read = ReadSequence(path);
  ASSERT_EQ(read.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(read.timestamps[0], 100.5);
  EXPECT_DOUBLE_EQ(read.timestamps[1], 100.55);
  EXPECT_NEAR(read.FrameRate(), 20.0, 1e-6);
  EXPECT_EQ(read.frames[1]->GetBufferPointer()[0], 120.0f);
  EXPECT_DOUBLE_EQ(read.frames[0]->GetSpacing()[0], 0.5);
}

class VideoFormat
  : public FormatTest
  , public ::testing::WithParamInterface<const char *>
{};

TEST_P(VideoFormat, RoundTripKeepsFramesAndFrameRate)
{
  const ImageSequence sequence = MakeSequence(12, 64, 48, false, false);
  const fs::path path = m_Folder / (std::string("clip") + GetParam());
  try
  {
    WriteSequence(sequence, path);
  }
  catch (const std::runtime_error & e)
  {
    if (std::string(e.what()).find("no video encoder") != std::string::npos)
    {
      GTEST_SKIP() << e.what();
    }
    throw;
  }
  EXPECT_TRUE(HiddenEntries().empty());
  const ImageSequence read = ReadSequence(path);
  ImageSequence rounded = sequence;
  for (auto & frame : rounded.frames)
  {
    frame = Rounded(frame);
  }
  // Video keeps neither float values nor geometry; gray levels survive the lossy codec approximately.
  ExpectSameSequence(rounded, read, 12.0, false, false);
  EXPECT_NEAR(read.FrameRate(), 10.0, 0.01);
  EXPECT_DOUBLE_EQ(read.timestamps.front(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Formats, VideoFormat, ::testing::Values(".mp4", ".avi"),
                         [](const auto & info) { return std::string(info.param + 1); });

// ---- DICOM multi-frame ultrasound

using DicomVolume = itk::Image<unsigned char, 3>;

DicomVolume::Pointer MakeDicomVolume(unsigned frames)
{
  auto volume = DicomVolume::New();
  DicomVolume::SizeType size = { { 24, 16, frames } };
  volume->SetRegions(size);
  const double spacing[3] = { 0.25, 0.4, 1.0 };
  volume->SetSpacing(spacing);
  volume->Allocate();
  for (size_t i = 0; i < size_t(24) * 16 * frames; ++i)
  {
    volume->GetBufferPointer()[i] = static_cast<unsigned char>((i * 7) % 256);
  }
  return volume;
}

/** Writes `volume` as one multi-frame DICOM file of the Ultrasound Multi-frame Image Storage class. */
void WriteMultiFrameDicom(DicomVolume * volume, const fs::path & path, const char * frameTimeMs)
{
  itk::MetaDataDictionary & dictionary = volume->GetMetaDataDictionary();
  itk::EncapsulateMetaData<std::string>(dictionary, "0008|0060", "US");
  itk::EncapsulateMetaData<std::string>(dictionary, "0008|0016", "1.2.840.10008.5.1.4.1.1.3.1");
  itk::EncapsulateMetaData<std::string>(dictionary, "0010|0010", "Phantom^Lung");
  if (frameTimeMs)
  {
    itk::EncapsulateMetaData<std::string>(dictionary, "0018|1063", frameTimeMs);
  }
  auto io = itk::GDCMImageIO::New();
  auto writer = itk::ImageFileWriter<DicomVolume>::New();
  writer->SetInput(volume);
  writer->SetImageIO(io);
  writer->SetFileName(path.string());
  writer->Update();
}

void ExpectDicomFrames(const ImageSequence & read, const DicomVolume * volume)
{
  const auto size = volume->GetLargestPossibleRegion().GetSize();
  ASSERT_EQ(read.frames.size(), size[2]);
  for (size_t k = 0; k < size[2]; ++k)
  {
    ASSERT_EQ(read.frames[k]->GetLargestPossibleRegion().GetSize()[0], size[0]);
    ASSERT_EQ(read.frames[k]->GetLargestPossibleRegion().GetSize()[1], size[1]);
    const size_t pixels = size[0] * size[1];
    for (size_t i = 0; i < pixels; i += 13)
    {
      ASSERT_EQ(read.frames[k]->GetBufferPointer()[i], float(volume->GetBufferPointer()[k * pixels + i]))
        << "frame " << k << " pixel " << i;
    }
  }
  // The pixel size of ultrasound IODs is in the Sequence of Ultrasound Regions, which GDCM neither writes nor
  // reads as spacing: the frames come back with ITK's default spacing.
  EXPECT_GT(read.frames[0]->GetSpacing()[0], 0.0);
  EXPECT_GT(read.frames[0]->GetSpacing()[1], 0.0);
}

TEST_F(FormatTest, DicomMultiFrameWithFrameTime)
{
  DicomVolume::Pointer volume = MakeDicomVolume(5);
  WriteMultiFrameDicom(volume, m_Folder / "cine.dcm", "40");
  const ImageSequence read = ReadSequence(m_Folder / "cine.dcm");
  ExpectDicomFrames(read, volume);
  ASSERT_EQ(read.timestamps.size(), 5u);
  EXPECT_NEAR(read.timestamps[0], 0.0, 1e-12);
  EXPECT_NEAR(read.timestamps[4], 0.16, 1e-9);
  EXPECT_NEAR(read.FrameRate(), 25.0, 1e-6);
  // The frame rate given by the user wins over the file's.
  EXPECT_NEAR(ReadSequence(m_Folder / "cine.dcm", 10.0).FrameRate(), 10.0, 1e-6);
}

TEST_F(FormatTest, DicomMultiFrameWithoutFrameTime)
{
  DicomVolume::Pointer volume = MakeDicomVolume(3);
  WriteMultiFrameDicom(volume, m_Folder / "cine.dcm", nullptr);
  const ImageSequence read = ReadSequence(m_Folder / "cine.dcm", 0.0, 2);
  ExpectDicomFrames(read, volume);
  EXPECT_GT(read.FrameRate(), 0.0);
}

TEST_F(FormatTest, DicomFolderWithOneMultiFrameFile)
{
  DicomVolume::Pointer volume = MakeDicomVolume(4);
  fs::create_directories(m_Folder / "study");
  // DICOM files often have no extension.
  WriteMultiFrameDicom(volume, m_Folder / "study" / "IM0001", "50");
  const ImageSequence read = ReadSequence(m_Folder / "study");
  ExpectDicomFrames(read, volume);
  EXPECT_NEAR(read.FrameRate(), 20.0, 1e-6);
}

TEST_F(FormatTest, DicomFolderWithoutDicomFiles)
{
  fs::create_directories(m_Folder / "empty");
  std::ofstream(m_Folder / "empty" / "notes.txt") << "no images here\n";
  EXPECT_THROW(ReadSequence(m_Folder / "empty"), std::runtime_error);
}

TEST_F(FormatTest, CorruptDicomFile)
{
  DicomVolume::Pointer volume = MakeDicomVolume(4);
  WriteMultiFrameDicom(volume, m_Folder / "cine.dcm", "50");
  const auto size = fs::file_size(m_Folder / "cine.dcm");
  fs::resize_file(m_Folder / "cine.dcm", size / 2);
  try
  {
    ReadSequence(m_Folder / "cine.dcm");
    FAIL() << "a truncated DICOM file was read";
  }
  catch (const std::runtime_error & e)
  {
    EXPECT_NE(std::string(e.what()).find("cine.dcm"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

// ---- Displacement fields

DisplacementFieldType::Pointer MakeField()
{
  const ImageType::Pointer image = MakeImage(14, 10);
  auto field = DisplacementFieldType::New();
  field->CopyInformation(image);
  field->SetRegions(image->GetLargestPossibleRegion());
  field->Allocate();
  VectorType * vectors = field->GetBufferPointer();
  for (size_t i = 0; i < 140; ++i)
  {
    vectors[i][0] = 0.01f * float(i);
    vectors[i][1] = -0.02f * float(i % 17);
  }
  return field;
}

void ExpectSameField(const DisplacementFieldType * expected, const DisplacementFieldType * read)
{
  ExpectSameGeometry(expected, read);
  for (size_t i = 0; i < expected->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
  {
    ASSERT_FLOAT_EQ(read->GetBufferPointer()[i][0], expected->GetBufferPointer()[i][0]) << i;
    ASSERT_FLOAT_EQ(read->GetBufferPointer()[i][1], expected->GetBufferPointer()[i][1]) << i;
  }
}

class FieldFormat
  : public FormatTest
  , public ::testing::WithParamInterface<const char *>
{};

TEST_P(FieldFormat, RoundTrip)
{
  const DisplacementFieldType::Pointer field = MakeField();
  const fs::path path = m_Folder / (std::string("field") + GetParam());
  WriteDisplacementField(field, path);
  EXPECT_TRUE(HiddenEntries().empty());
  ExpectSameField(field, ReadDisplacementField(path));
}

INSTANTIATE_TEST_SUITE_P(Formats, FieldFormat,
                         ::testing::Values(".h5", ".mha", ".nrrd", ".nii.gz", ".slicer.nrrd", ".slicer.mha"),
                         [](const auto & info) {
                           std::string name = info.param + 1;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST_F(FormatTest, SlicerFieldIsAThreeComponentSingleSliceVolume)
{
  const DisplacementFieldType::Pointer field = MakeField();
  WriteDisplacementField(field, m_Folder / "field.slicer.nrrd");
  using Vector3 = itk::Vector<float, 3>;
  using Field3 = itk::Image<Vector3, 3>;
  auto reader = itk::ImageFileReader<Field3>::New();
  reader->SetFileName((m_Folder / "field.slicer.nrrd").string());
  reader->Update();
  const Field3 * read = reader->GetOutput();
  EXPECT_EQ(reader->GetImageIO()->GetNumberOfComponents(), 3u);
  EXPECT_EQ(reader->GetImageIO()->GetNumberOfDimensions(), 3u);
  EXPECT_EQ(read->GetLargestPossibleRegion().GetSize()[2], 1u);
  EXPECT_NEAR(read->GetDirection()[0][1], field->GetDirection()[0][1], 1e-6);
  EXPECT_NEAR(read->GetDirection()[2][2], 1.0, 1e-12);
  EXPECT_NEAR(read->GetOrigin()[1], field->GetOrigin()[1], 1e-6);
  const Vector3 v = read->GetBufferPointer()[33];
  EXPECT_FLOAT_EQ(v[0], field->GetBufferPointer()[33][0]);
  EXPECT_FLOAT_EQ(v[1], field->GetBufferPointer()[33][1]);
  EXPECT_EQ(v[2], 0.0f);
  // Slicer loads a grid transform from a NRRD image of 3-vectors over three LPS domain axes.
  std::ifstream header(m_Folder / "field.slicer.nrrd", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(header)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("\n\n"));
  EXPECT_NE(text.find("space: left-posterior-superior"), std::string::npos) << text;
  EXPECT_NE(text.find("vector domain domain domain"), std::string::npos) << text;
}

} // namespace
