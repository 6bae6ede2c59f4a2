#include "uraftImageIO.h"

#include "itkDisplacementFieldTransform.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOBase.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkTransformFileWriter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <cmath>
#include <fstream>
#include <string>

namespace
{

namespace fs = std::filesystem;
using uraft::DisplacementFieldType;
using uraft::ImageType;

class ImageIOTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_Folder = fs::path(URAFT_BINARY_DIR) / "Testing" / "Temporary" / "ImageIO" / info->name();
    fs::remove_all(m_Folder);
    fs::create_directories(m_Folder);
  }
  void TearDown() override { fs::remove_all(m_Folder); }

  fs::path m_Folder;
};

ImageType::DirectionType Rotation(double degrees)
{
  const double a = degrees * M_PI / 180.0;
  ImageType::DirectionType direction;
  direction[0][0] = std::cos(a);
  direction[0][1] = -std::sin(a);
  direction[1][0] = std::sin(a);
  direction[1][1] = std::cos(a);
  return direction;
}

template <typename TImage>
void SetGeometry(TImage * image, unsigned int nx, unsigned int ny)
{
  typename TImage::SizeType size = { { nx, ny } };
  image->SetRegions(size);
  const double spacing[2] = { 0.3, 0.45 };
  const double origin[2] = { -12.5, 7.25 };
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(Rotation(20.0));
  image->Allocate();
}

ImageType::Pointer MakeImage()
{
  auto image = ImageType::New();
  SetGeometry(image.GetPointer(), 24, 17);
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    it.Set(static_cast<float>(3.5 * index[0] - 1.25 * index[1] + 0.125 * index[0] * index[1]));
  }
  return image;
}

DisplacementFieldType::Pointer MakeField()
{
  auto field = DisplacementFieldType::New();
  SetGeometry(field.GetPointer(), 24, 17);
  for (itk::ImageRegionIteratorWithIndex<DisplacementFieldType> it(field, field->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    uraft::VectorType v;
    v[0] = static_cast<float>(0.01 * index[0] - 0.5);
    v[1] = static_cast<float>(std::sin(0.3 * index[1]) * 1.5);
    it.Set(v);
  }
  return field;
}

void ExpectSameGeometry(const itk::ImageBase<2> * expected, const itk::ImageBase<2> * actual)
{
  EXPECT_EQ(expected->GetLargestPossibleRegion(), actual->GetLargestPossibleRegion());
  for (unsigned int i = 0; i < 2; ++i)
  {
    EXPECT_NEAR(expected->GetSpacing()[i], actual->GetSpacing()[i], 1e-6);
    EXPECT_NEAR(expected->GetOrigin()[i], actual->GetOrigin()[i], 1e-5);
    for (unsigned int j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(expected->GetDirection()[i][j], actual->GetDirection()[i][j], 1e-6);
    }
  }
  EXPECT_TRUE(uraft::SameGrid(expected, actual));
}

class ImageRoundTrip
  : public ImageIOTest
  , public ::testing::WithParamInterface<const char *>
{};

TEST_P(ImageRoundTrip, KeepsValuesAndGeometry)
{
  const auto image = MakeImage();
  const fs::path path = m_Folder / (std::string("image") + GetParam());
  uraft::WriteImage(image, path);
  ASSERT_TRUE(fs::exists(path));
  const auto read = uraft::ReadImage(path);
  ExpectSameGeometry(image, read);
  itk::ImageRegionConstIterator<ImageType> a(image, image->GetBufferedRegion());
  itk::ImageRegionConstIterator<ImageType> b(read, read->GetBufferedRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    ASSERT_FLOAT_EQ(a.Get(), b.Get());
  }
  // Nothing but the target is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(m_Folder), fs::directory_iterator()), 1);
}

INSTANTIATE_TEST_SUITE_P(Formats, ImageRoundTrip, ::testing::Values(".mha", ".nrrd", ".nii.gz"));

class FieldRoundTrip
  : public ImageIOTest
  , public ::testing::WithParamInterface<const char *>
{};

TEST_P(FieldRoundTrip, KeepsVectorsAndGeometry)
{
  const auto field = MakeField();
  const fs::path path = m_Folder / (std::string("field") + GetParam());
  uraft::WriteDisplacementField(field, path);
  ASSERT_TRUE(fs::exists(path));
  const auto read = uraft::ReadDisplacementField(path);
  ExpectSameGeometry(field, read);
  itk::ImageRegionConstIterator<DisplacementFieldType> a(field, field->GetBufferedRegion());
  itk::ImageRegionConstIterator<DisplacementFieldType> b(read, read->GetBufferedRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    ASSERT_FLOAT_EQ(a.Get()[0], b.Get()[0]);
    ASSERT_FLOAT_EQ(a.Get()[1], b.Get()[1]);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(m_Folder), fs::directory_iterator()), 1);
}

INSTANTIATE_TEST_SUITE_P(Formats, FieldRoundTrip, ::testing::Values(".mha", ".nrrd", ".nii.gz", ".h5"));

TEST_F(ImageIOTest, ReadsDoublePrecisionTransform)
{
  // Other tools write displacement-field transforms in double precision.
  using DoubleField = itk::Image<itk::Vector<double, 2>, 2>;
  auto field = DoubleField::New();
  SetGeometry(field.GetPointer(), 9, 8);
  itk::Vector<double, 2> v;
  v[0] = 0.75;
  v[1] = -1.25;
  field->FillBuffer(v);
  auto transform = itk::DisplacementFieldTransform<double, 2>::New();
  transform->SetDisplacementField(field);
  const fs::path path = m_Folder / "double.h5";
  auto writer = itk::TransformFileWriterTemplate<double>::New();
  writer->SetInput(transform);
  writer->SetFileName(path.string());
  writer->Update();
  const auto read = uraft::ReadDisplacementField(path);
  EXPECT_TRUE(uraft::SameGrid(field, read));
  EXPECT_FLOAT_EQ(read->GetPixel({ { 4, 4 } })[0], 0.75f);
  EXPECT_FLOAT_EQ(read->GetPixel({ { 4, 4 } })[1], -1.25f);
}

TEST_F(ImageIOTest, FieldFileOfVectorImageHasTwoComponents)
{
  const fs::path path = m_Folder / "field.mha";
  uraft::WriteDisplacementField(MakeField(), path);
  auto io = itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  ASSERT_TRUE(io);
  io->SetFileName(path.string());
  io->ReadImageInformation();
  EXPECT_EQ(io->GetNumberOfDimensions(), 2u);
  EXPECT_EQ(io->GetNumberOfComponents(), 2u);
  EXPECT_EQ(io->GetComponentType(), itk::IOComponentEnum::FLOAT);
}

TEST_F(ImageIOTest, ReadsThreeComponentFieldWithZeroZ)
{
  using Field3 = itk::Image<itk::Vector<float, 3>, 2>;
  auto field3 = Field3::New();
  SetGeometry(field3.GetPointer(), 8, 6);
  itk::Vector<float, 3> v;
  v[0] = 1.5f;
  v[1] = -2.0f;
  v[2] = 0.0f;
  field3->FillBuffer(v);
  const fs::path path = m_Folder / "field3.nrrd";
  itk::WriteImage(field3, path.string());
  const auto field = uraft::ReadDisplacementField(path);
  EXPECT_TRUE(uraft::SameGrid(field3, field));
  EXPECT_FLOAT_EQ(field->GetPixel({ { 3, 2 } })[0], 1.5f);
  EXPECT_FLOAT_EQ(field->GetPixel({ { 3, 2 } })[1], -2.0f);

  v[2] = 0.5f;
  field3->FillBuffer(v);
  itk::WriteImage(field3, path.string());
  EXPECT_THROW(uraft::ReadDisplacementField(path), std::runtime_error);
}

TEST_F(ImageIOTest, PngIsEightBitAndClamped)
{
  auto image = ImageType::New();
  ImageType::SizeType size = { { 4, 3 } };
  image->SetRegions(size);
  image->Allocate();
  image->FillBuffer(100.4f);
  image->SetPixel({ { 0, 0 } }, -20.0f);
  image->SetPixel({ { 1, 0 } }, 300.0f);
  const fs::path path = m_Folder / "image.png";
  uraft::WriteImage(image, path);
  auto io = itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  ASSERT_TRUE(io);
  io->SetFileName(path.string());
  io->ReadImageInformation();
  EXPECT_EQ(io->GetComponentType(), itk::IOComponentEnum::UCHAR);
  const auto read = uraft::ReadImage(path);
  EXPECT_FLOAT_EQ(read->GetPixel({ { 0, 0 } }), 0.0f);
  EXPECT_FLOAT_EQ(read->GetPixel({ { 1, 0 } }), 255.0f);
  EXPECT_FLOAT_EQ(read->GetPixel({ { 2, 2 } }), 100.0f);
}

TEST_F(ImageIOTest, MhaKeepsFloatPixels)
{
  const fs::path path = m_Folder / "image.mha";
  uraft::WriteImage(MakeImage(), path);
  auto io = itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  io->SetFileName(path.string());
  io->ReadImageInformation();
  EXPECT_EQ(io->GetComponentType(), itk::IOComponentEnum::FLOAT);
}

/** The message of the std::runtime_error thrown by `f`, or "" if none was thrown. */
template <typename F>
std::string ErrorOf(F f)
{
  try
  {
    f();
  }
  catch (const std::runtime_error & e)
  {
    return e.what();
  }
  return {};
}

void ExpectOneLineErrorNaming(const std::string & message, const fs::path & path)
{
  EXPECT_FALSE(message.empty());
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.rfind(path.string(), 0), 0u) << message;
}

TEST_F(ImageIOTest, MissingFile)
{
  const fs::path path = m_Folder / "missing.mha";
  const std::string message = ErrorOf([&] { uraft::ReadImage(path); });
  ExpectOneLineErrorNaming(message, path);
  EXPECT_NE(message.find("no such file"), std::string::npos) << message;
  ExpectOneLineErrorNaming(ErrorOf([&] { uraft::ReadDisplacementField(path); }), path);
  const fs::path h5 = m_Folder / "missing.h5";
  ExpectOneLineErrorNaming(ErrorOf([&] { uraft::ReadDisplacementField(h5); }), h5);
}

TEST_F(ImageIOTest, TextFile)
{
  for (const char * name : { "notes.txt", "notes.mha", "notes.png", "notes.h5" })
  {
    const fs::path path = m_Folder / name;
    std::ofstream(path) << "This is not an image.\nSecond line.\n";
    ExpectOneLineErrorNaming(ErrorOf([&] { uraft::ReadImage(path); }), path);
    ExpectOneLineErrorNaming(ErrorOf([&] { uraft::ReadDisplacementField(path); }), path);
  }
}

TEST_F(ImageIOTest, TruncatedMha)
{
  const fs::path path = m_Folder / "image.mha";
  auto image = ImageType::New();
  ImageType::SizeType size = { { 64, 64 } };
  image->SetRegions(size);
  image->Allocate();
  image->FillBuffer(1.0f);
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(path.string());
  writer->SetUseCompression(false);
  writer->Update();
  fs::resize_file(path, fs::file_size(path) - 1000);
  ExpectOneLineErrorNaming(ErrorOf([&] { uraft::ReadImage(path); }), path);
  EXPECT_NE(ErrorOf([&] { uraft::ReadImage(path); }).find("truncated"), std::string::npos);

  // Compressed pixels cut short.
  image->SetPixel({ { 5, 7 } }, 3.0f); // some content for zlib
  writer->SetUseCompression(true);
  writer->Update();
  fs::resize_file(path, fs::file_size(path) - 20);
  ExpectOneLineErrorNaming(ErrorOf([&] { uraft::ReadImage(path); }), path);

  // A .mhd whose .raw file is short.
  const fs::path mhd = m_Folder / "image.mhd";
  writer->SetFileName(mhd.string());
  writer->SetUseCompression(false);
  writer->Update();
  const fs::path raw = m_Folder / "image.raw";
  ASSERT_TRUE(fs::exists(raw));
  fs::resize_file(raw, fs::file_size(raw) / 2);
  ExpectOneLineErrorNaming(ErrorOf([&] { uraft::ReadImage(mhd); }), mhd);
}

TEST_F(ImageIOTest, RejectsVolume)
{
  using VolumeType = itk::Image<float, 3>;
  auto volume = VolumeType::New();
  VolumeType::SizeType size = { { 8, 8, 64 } };
  volume->SetRegions(size);
  volume->Allocate();
  volume->FillBuffer(0.0f);
  const fs::path path = m_Folder / "volume.mha";
  itk::WriteImage(volume, path.string());
  const std::string message = ErrorOf([&] { uraft::ReadImage(path); });
  EXPECT_EQ(message, path.string() + ": expected a 2-D image, got a 3-D volume of 64 slices");
}

TEST_F(ImageIOTest, AcceptsSingleSliceVolume)
{
  using VolumeType = itk::Image<float, 3>;
  auto volume = VolumeType::New();
  VolumeType::SizeType size = { { 9, 7, 1 } };
  volume->SetRegions(size);
  const double spacing[3] = { 0.3, 0.4, 2.0 };
  const double origin[3] = { 1.0, -2.0, 5.0 };
  volume->SetSpacing(spacing);
  volume->SetOrigin(origin);
  volume->Allocate();
  volume->FillBuffer(0.0f);
  volume->SetPixel({ { 4, 3, 0 } }, 7.0f);
  const fs::path path = m_Folder / "slice.nrrd";
  itk::WriteImage(volume, path.string());
  const auto image = uraft::ReadImage(path);
  EXPECT_EQ(image->GetLargestPossibleRegion().GetSize(), (ImageType::SizeType{ { 9, 7 } }));
  EXPECT_DOUBLE_EQ(image->GetSpacing()[1], 0.4);
  EXPECT_DOUBLE_EQ(image->GetOrigin()[0], 1.0);
  EXPECT_FLOAT_EQ(image->GetPixel({ { 4, 3 } }), 7.0f);
}

TEST(WithFinitePixels, NonFinitePixelsBecomeTheBackground)
{
  auto image = ImageType::New();
  ImageType::SizeType size = { { 4, 3 } };
  image->SetRegions(size);
  const double spacing[2] = { 0.2, 0.4 };
  image->SetSpacing(spacing);
  image->Allocate();
  image->FillBuffer(7.0F);
  EXPECT_EQ(uraft::WithFinitePixels(image).GetPointer(), image.GetPointer()) << "a finite image is not copied";

  image->SetPixel({ { 1, 1 } }, -2.0F);
  image->SetPixel({ { 0, 0 } }, std::numeric_limits<float>::quiet_NaN());
  image->SetPixel({ { 3, 2 } }, -std::numeric_limits<float>::infinity());
  const auto finite = uraft::WithFinitePixels(image);
  ASSERT_NE(finite.GetPointer(), image.GetPointer());
  EXPECT_TRUE(uraft::SameGrid(finite, image));
  EXPECT_EQ(finite->GetPixel({ { 0, 0 } }), -2.0F);
  EXPECT_EQ(finite->GetPixel({ { 3, 2 } }), -2.0F);
  EXPECT_EQ(finite->GetPixel({ { 2, 1 } }), 7.0F);
  EXPECT_TRUE(std::isnan(image->GetPixel({ { 0, 0 } }))) << "the input is left alone";

  image->FillBuffer(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(uraft::WithFinitePixels(image)->GetPixel({ { 2, 2 } }), 0.0F);
}

TEST(ResampleOntoGrid, LinearImageIsReproduced)
{
  // The moving image samples f(p) = 2 + 0.5 px - 0.25 py (p in mm) on a rotated grid; linear interpolation
  // reproduces a linear function exactly inside the moving image's extent.
  auto f = [](const itk::Point<double, 2> & p) { return 2.0 + 0.5 * p[0] - 0.25 * p[1]; };
  auto moving = ImageType::New();
  ImageType::SizeType movingSize = { { 80, 80 } };
  moving->SetRegions(movingSize);
  const double movingSpacing[2] = { 0.5, 0.5 };
  const double movingOrigin[2] = { -5.0, -25.0 };
  moving->SetSpacing(movingSpacing);
  moving->SetOrigin(movingOrigin);
  moving->SetDirection(Rotation(30.0));
  moving->Allocate();
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(moving, moving->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    itk::Point<double, 2> p;
    moving->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(static_cast<float>(f(p)));
  }
  auto fixed = ImageType::New();
  ImageType::SizeType fixedSize = { { 30, 20 } };
  fixed->SetRegions(fixedSize);
  const double fixedSpacing[2] = { 0.3, 0.7 };
  const double fixedOrigin[2] = { 10.0, 0.0 };
  fixed->SetSpacing(fixedSpacing);
  fixed->SetOrigin(fixedOrigin);
  fixed->Allocate();
  fixed->FillBuffer(0.0f);

  EXPECT_FALSE(uraft::SameGrid(moving, fixed));
  const auto resampled = uraft::ResampleOntoGrid(moving, fixed);
  EXPECT_TRUE(uraft::SameGrid(resampled, fixed));
  unsigned int inside = 0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(resampled, resampled->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    itk::Point<double, 2> p;
    resampled->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    itk::ContinuousIndex<double, 2> c;
    moving->TransformPhysicalPointToContinuousIndex(p, c);
    if (c[0] >= 0 && c[1] >= 0 && c[0] <= 79 && c[1] <= 79)
    {
      ++inside;
      EXPECT_NEAR(it.Get(), f(p), 1e-4);
    }
  }
  EXPECT_GT(inside, 500u);

  // Same grid: the image itself comes back.
  EXPECT_EQ(uraft::ResampleOntoGrid(moving, moving).GetPointer(), moving.GetPointer());
}

TEST(SameGrid, DetectsEachDifference)
{
  const auto a = MakeImage();
  auto b = ImageType::New();
  b->CopyInformation(a);
  b->SetRegions(a->GetLargestPossibleRegion());
  EXPECT_TRUE(uraft::SameGrid(a, b));
  auto origin = a->GetOrigin();
  origin[1] += 0.01;
  b->SetOrigin(origin);
  EXPECT_FALSE(uraft::SameGrid(a, b));
  b->SetOrigin(a->GetOrigin());
  b->SetDirection(Rotation(21.0));
  EXPECT_FALSE(uraft::SameGrid(a, b));
  b->SetDirection(a->GetDirection());
  auto spacing = a->GetSpacing();
  spacing[0] *= 1.01;
  b->SetSpacing(spacing);
  EXPECT_FALSE(uraft::SameGrid(a, b));
  b->SetSpacing(a->GetSpacing());
  ImageType::SizeType size = { { 24, 18 } };
  b->SetRegions(size);
  EXPECT_FALSE(uraft::SameGrid(a, b));
}

} // namespace
