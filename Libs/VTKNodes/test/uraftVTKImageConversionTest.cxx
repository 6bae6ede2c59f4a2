#include "uraftVTKImageConversion.h"

#include "uraftVTKNodesTestUtilities.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <gtest/gtest.h>

namespace
{

using namespace uraft;

template <typename TImage>
void ExpectSameGeometry(const TImage * a, const TImage * b)
{
  EXPECT_EQ(a->GetLargestPossibleRegion(), b->GetLargestPossibleRegion());
  for (unsigned d = 0; d < TImage::ImageDimension; ++d)
  {
    EXPECT_DOUBLE_EQ(a->GetSpacing()[d], b->GetSpacing()[d]);
    EXPECT_DOUBLE_EQ(a->GetOrigin()[d], b->GetOrigin()[d]);
    for (unsigned e = 0; e < TImage::ImageDimension; ++e)
    {
      EXPECT_DOUBLE_EQ(a->GetDirection()[d][e], b->GetDirection()[d][e]);
    }
  }
}

TEST(VTKImageConversion, ScalarImageRoundTripKeepsGeometryAndPhysicalPoints)
{
  const auto image = test::MakeTestImage(37, 23, 0.4);
  const auto vtk = ToVTKImage(image.GetPointer());
  int dims[3];
  vtk->GetDimensions(dims);
  EXPECT_EQ(dims[0], 37);
  EXPECT_EQ(dims[1], 23);
  EXPECT_EQ(dims[2], 1);
  // The same index maps to the same physical point in both toolkits.
  const ImageType::IndexType index{ { 11, 17 } };
  ImageType::PointType itkPoint;
  image->TransformIndexToPhysicalPoint(index, itkPoint);
  double vtkPoint[3];
  vtk->TransformIndexToPhysicalPoint(11, 17, 0, vtkPoint);
  EXPECT_NEAR(vtkPoint[0], itkPoint[0], 1e-12);
  EXPECT_NEAR(vtkPoint[1], itkPoint[1], 1e-12);
  EXPECT_NEAR(vtkPoint[2], 0.0, 1e-12);
  EXPECT_FLOAT_EQ(vtk->GetScalarComponentAsFloat(11, 17, 0, 0), image->GetPixel(index));

  const auto back = ToITKImage(vtk);
  ExpectSameGeometry<ImageType>(image, back);
  for (unsigned i = 0; i < image->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
  {
    ASSERT_EQ(image->GetBufferPointer()[i], back->GetBufferPointer()[i]);
  }
}

TEST(VTKImageConversion, AConfidenceArrayGoesBesideTheField)
{
  auto field = DisplacementFieldType::New();
  field->SetRegions(DisplacementFieldType::SizeType{ { 6, 4 } });
  field->Allocate();
  field->FillBuffer(VectorType(0.5f));
  auto confidence = ImageType::New();
  confidence->SetRegions(ImageType::SizeType{ { 6, 4 } });
  confidence->Allocate();
  for (std::size_t i = 0; i < 24; ++i)
  {
    confidence->GetBufferPointer()[i] = static_cast<float>(i) / 24.0f;
  }
  auto image = ToVTKImage(field);
  AddConfidenceArray(image, confidence);
  auto * array = image->GetPointData()->GetArray("Confidence");
  ASSERT_NE(array, nullptr);
  EXPECT_FLOAT_EQ(static_cast<float>(array->GetComponent(5, 0)), 5.0f / 24.0f);
  EXPECT_STREQ(image->GetPointData()->GetScalars()->GetName(), "Displacement"); // still the active scalars
  auto small = ImageType::New();
  small->SetRegions(ImageType::SizeType{ { 2, 2 } });
  small->Allocate();
  EXPECT_THROW(AddConfidenceArray(image, small), std::invalid_argument);
}

TEST(VTKImageConversion, NonZeroStartIndexBecomesTheExtent)
{
  auto image = test::MakeGrid<ImageType>(8, 6, 0.0, 5);
  image->FillBuffer(2.5f);
  const auto vtk = ToVTKImage(image.GetPointer());
  int extent[6];
  vtk->GetExtent(extent);
  EXPECT_EQ(extent[0], 5);
  EXPECT_EQ(extent[1], 12);
  EXPECT_EQ(extent[2], 5);
  EXPECT_EQ(extent[3], 10);
  ExpectSameGeometry<ImageType>(image, ToITKImage(vtk));
}

TEST(VTKImageConversion, DisplacementFieldRoundTripWithTwoAndThreeComponents)
{
  const auto grid = test::MakeTestImage(19, 27, -0.3);
  const auto field = test::MakeTestField(grid, 2.0);
  for (const int components : { 2, 3 })
  {
    const auto vtk = ToVTKImage(field.GetPointer(), components);
    ASSERT_NE(vtk->GetPointData()->GetScalars(), nullptr);
    EXPECT_EQ(vtk->GetPointData()->GetScalars()->GetNumberOfComponents(), components);
    EXPECT_STREQ(vtk->GetPointData()->GetScalars()->GetName(), "Displacement");
    EXPECT_EQ(vtk->GetPointData()->GetVectors() != nullptr, components == 3);
    const auto back = ToITKDisplacementField(vtk);
    ExpectSameGeometry<DisplacementFieldType>(field, back);
    for (unsigned i = 0; i < field->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
    {
      ASSERT_EQ(field->GetBufferPointer()[i], back->GetBufferPointer()[i]);
    }
  }
  EXPECT_THROW(ToVTKImage(field.GetPointer(), 4), std::invalid_argument);
}

TEST(VTKImageConversion, SequencesKeepFramesAndTimestamps)
{
  const auto grid = test::MakeTestImage(12, 10, 0.2);
  DisplacementFieldSequence fields;
  for (int k = 0; k < 5; ++k)
  {
    fields.fields.push_back(test::MakeTestField(grid, 0.5 * k));
    fields.timestamps.push_back(3.0 + 0.125 * k + (k == 3 ? 0.01 : 0.0));
  }
  const auto vtk = ToVTKImage(fields);
  int dims[3];
  vtk->GetDimensions(dims);
  EXPECT_EQ(dims[2], 5);
  EXPECT_NEAR(vtk->GetSpacing()[2], 0.125, 1e-12);
  EXPECT_NEAR(vtk->GetOrigin()[2], 3.0, 1e-12);
  ASSERT_NE(vtk->GetFieldData()->GetArray("Timestamps"), nullptr);
  // The in-plane direction is kept, the frame axis stays orthogonal.
  EXPECT_NEAR(vtk->GetDirectionMatrix()->GetElement(0, 1), grid->GetDirection()[0][1], 1e-12);
  EXPECT_NEAR(vtk->GetDirectionMatrix()->GetElement(2, 2), 1.0, 1e-12);
  EXPECT_FLOAT_EQ(vtk->GetScalarComponentAsFloat(4, 7, 3, 1), fields.fields[3]->GetPixel({ { 4, 7 } })[1]);

  const auto back = ToITKDisplacementFieldSequence(vtk);
  ASSERT_EQ(back.fields.size(), 5u);
  EXPECT_EQ(back.timestamps, fields.timestamps);
  for (int k = 0; k < 5; ++k)
  {
    ExpectSameGeometry<DisplacementFieldType>(fields.fields[k], back.fields[k]);
    EXPECT_EQ(back.fields[k]->GetPixel({ { 9, 2 } }), fields.fields[k]->GetPixel({ { 9, 2 } }));
  }

  // Without the time stamps array the times come from the z axis.
  vtk->GetFieldData()->RemoveArray("Timestamps");
  const auto untimed = ToITKDisplacementFieldSequence(vtk);
  EXPECT_NEAR(untimed.timestamps[4], 3.5, 1e-12);
}

TEST(VTKImageConversion, SequenceImageRoundTrip)
{
  auto volume = SequenceImageType::New();
  SequenceImageType::RegionType region;
  region.SetSize({ { 6, 5, 4 } });
  volume->SetRegions(region);
  const double spacing[3] = { 0.2, 0.3, 0.125 };
  const double origin[3] = { 1.0, -2.0, 0.5 };
  volume->SetSpacing(spacing);
  volume->SetOrigin(origin);
  volume->Allocate();
  for (unsigned i = 0; i < region.GetNumberOfPixels(); ++i)
  {
    volume->GetBufferPointer()[i] = static_cast<float>(i);
  }
  const auto back = ToITKSequenceImage(ToVTKImage(volume.GetPointer()));
  ExpectSameGeometry<SequenceImageType>(volume, back);
  EXPECT_EQ(back->GetPixel({ { 3, 2, 1 } }), volume->GetPixel({ { 3, 2, 1 } }));
}

TEST(VTKImageConversion, RejectsWhatIsNotA2DImage)
{
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(4, 4, 3);
  volume->AllocateScalars(VTK_FLOAT, 1);
  EXPECT_THROW(ToITKImage(volume), std::invalid_argument);

  vtkNew<vtkImageData> tilted;
  tilted->SetDimensions(4, 4, 1);
  tilted->AllocateScalars(VTK_FLOAT, 1);
  tilted->SetDirectionMatrix(1, 0, 0, 0, 0, 1, 0, 1, 0);
  EXPECT_THROW(ToITKImage(tilted), std::invalid_argument);

  vtkNew<vtkImageData> rgb;
  rgb->SetDimensions(4, 4, 1);
  rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  EXPECT_THROW(ToITKImage(rgb), std::invalid_argument);
  EXPECT_NO_THROW(ToITKDisplacementField(rgb)); // 3 components: x, y and a dropped z

  vtkNew<vtkImageData> empty;
  EXPECT_THROW(ToITKImage(empty), std::invalid_argument);
  EXPECT_THROW(ToITKImage(nullptr), std::invalid_argument);

  // Other scalar types are cast to float.
  vtkNew<vtkImageData> bytes;
  bytes->SetDimensions(3, 2, 1);
  bytes->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  bytes->SetScalarComponentFromDouble(2, 1, 0, 0, 200.0);
  EXPECT_FLOAT_EQ(ToITKImage(bytes)->GetPixel({ { 2, 1 } }), 200.0f);
}

} // namespace
