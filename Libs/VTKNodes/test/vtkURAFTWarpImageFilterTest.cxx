#include "vtkURAFTWarpImageFilter.h"

#include "uraftVTKImageConversion.h"
#include "uraftVTKNodesTestUtilities.h"

#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace
{

using namespace uraft;

struct Agreement
{
  double maximumInside = 0.0; ///< largest difference where both warps sample inside the image
  std::size_t disagreeing = 0; ///< pixels differing by more than 1e-3 (where one warp pads and the other not)
  std::size_t pixels = 0;
};

Agreement Compare(const ImageType * itk, vtkImageData * vtk)
{
  const auto converted = ToITKImage(vtk);
  EXPECT_TRUE(converted->GetLargestPossibleRegion() == itk->GetLargestPossibleRegion());
  for (unsigned d = 0; d < 2; ++d)
  {
    EXPECT_NEAR(converted->GetSpacing()[d], itk->GetSpacing()[d], 1e-12);
    EXPECT_NEAR(converted->GetOrigin()[d], itk->GetOrigin()[d], 1e-12);
    for (unsigned e = 0; e < 2; ++e)
    {
      EXPECT_NEAR(converted->GetDirection()[d][e], itk->GetDirection()[d][e], 1e-12);
    }
  }
  Agreement agreement;
  agreement.pixels = itk->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < agreement.pixels; ++i)
  {
    const float a = itk->GetBufferPointer()[i];
    const float b = converted->GetBufferPointer()[i];
    const double difference = std::abs(static_cast<double>(a) - b);
    if (difference > 1e-3)
    {
      ++agreement.disagreeing;
    }
    if (a != 0.0f && b != 0.0f)
    {
      agreement.maximumInside = std::max(agreement.maximumInside, difference);
    }
  }
  return agreement;
}

vtkSmartPointer<vtkImageData> Warp(vtkImageData * image, vtkImageData * field)
{
  vtkNew<vtkURAFTWarpImageFilter> warp;
  warp->SetInputData(image);
  warp->SetDisplacementFieldData(field);
  warp->Update();
  vtkSmartPointer<vtkImageData> output = warp->GetOutput();
  return output;
}

void CheckAgainstITK(double angle, int components)
{
  const auto image = test::MakeTestImage(64, 48, angle);
  const auto field = test::MakeTestField(image, 2.5); // up to ~8 pixels
  const auto expected = test::ITKWarp(image, field);
  const auto warped = Warp(ToVTKImage(image.GetPointer()), ToVTKImage(field.GetPointer(), components));
  const Agreement agreement = Compare(expected, warped);
  EXPECT_LT(agreement.maximumInside, 1e-3) << "angle " << angle;
  // Only pixels whose source lies exactly at the half-pixel border may be padded by one warp and not the other.
  EXPECT_LE(agreement.disagreeing, agreement.pixels / 200) << "angle " << angle;
}

TEST(vtkURAFTWarpImageFilter, AgreesWithITKWarpImageFilterOnAnisotropicOffsetGrid)
{
  CheckAgainstITK(0.0, 2);
  CheckAgainstITK(0.0, 3);
}

TEST(vtkURAFTWarpImageFilter, AgreesWithITKWarpImageFilterOnRotatedGrid)
{
  CheckAgainstITK(0.35, 2);
}

TEST(vtkURAFTWarpImageFilter, FieldOnAnotherGridThanTheImage)
{
  // The output follows the field's grid, as itk::WarpImageFilter with SetOutputParametersFromImage(field).
  const auto image = test::MakeTestImage(64, 48, 0.0);
  auto grid = test::MakeGrid<ImageType>(40, 30, 0.1);
  const double spacing[2] = { 0.37, 0.52 };
  grid->SetSpacing(spacing);
  const double origin[2] = { -10.0, 9.0 };
  grid->SetOrigin(origin);
  const auto field = test::MakeTestField(grid, 1.5);
  const auto expected = test::ITKWarp(image, field);
  const auto warped = Warp(ToVTKImage(image.GetPointer()), ToVTKImage(field.GetPointer()));
  const Agreement agreement = Compare(expected, warped);
  EXPECT_LT(agreement.maximumInside, 1e-3);
  EXPECT_LE(agreement.disagreeing, agreement.pixels / 100);
}

TEST(vtkURAFTWarpImageFilter, ZeroFieldIsTheIdentityAndTranslationShifts)
{
  const auto image = test::MakeTestImage(32, 32);
  auto field = test::MakeTestField(image, 0.0);
  const auto vtkImage = ToVTKImage(image.GetPointer());
  const auto identity = ToITKImage(Warp(vtkImage, ToVTKImage(field.GetPointer())));
  for (std::size_t i = 0; i < 32 * 32; ++i)
  {
    ASSERT_NEAR(identity->GetBufferPointer()[i], image->GetBufferPointer()[i], 1e-3);
  }
  // u = (+2 pixels in x, +1 pixel in y): out(i, j) = in(i + 2, j + 1).
  VectorType shift;
  shift[0] = static_cast<float>(2 * image->GetSpacing()[0]);
  shift[1] = static_cast<float>(image->GetSpacing()[1]);
  field->FillBuffer(shift);
  const auto shifted = ToITKImage(Warp(vtkImage, ToVTKImage(field.GetPointer())));
  EXPECT_NEAR(shifted->GetPixel({ { 10, 10 } }), image->GetPixel({ { 12, 11 } }), 1e-3);
  EXPECT_NEAR(shifted->GetPixel({ { 29, 30 } }), image->GetPixel({ { 31, 31 } }), 1e-3);
  EXPECT_EQ(shifted->GetPixel({ { 31, 31 } }), 0.0f); // mapped outside: background
}

TEST(vtkURAFTWarpImageFilter, SettingsAndMissingField)
{
  vtkNew<vtkURAFTWarpImageFilter> warp;
  EXPECT_EQ(warp->GetInterpolationMode(), vtkURAFTWarpImageFilter::Linear);
  warp->SetInterpolationModeToNearest();
  EXPECT_EQ(warp->GetInterpolationMode(), vtkURAFTWarpImageFilter::Nearest);
  warp->SetBackgroundValue(-1.0);
  std::ostringstream print;
  warp->Print(print);
  EXPECT_NE(print.str().find("InterpolationMode: Nearest"), std::string::npos);
  EXPECT_NE(print.str().find("BackgroundValue: -1"), std::string::npos);
  EXPECT_EQ(warp->GetNumberOfInputPorts(), 2);

  // Background value and nearest interpolation.
  const auto image = test::MakeTestImage(16, 16);
  auto field = test::MakeTestField(image, 0.0);
  VectorType far;
  far[0] = 100.0f;
  far[1] = 0.0f;
  field->FillBuffer(far);
  warp->SetInputData(ToVTKImage(image.GetPointer()));
  warp->SetDisplacementFieldData(ToVTKImage(field.GetPointer()));
  warp->Update();
  EXPECT_EQ(warp->GetOutput()->GetScalarComponentAsDouble(3, 3, 0, 0), -1.0);
}

} // namespace
