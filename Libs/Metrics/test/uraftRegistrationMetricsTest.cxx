#include "uraftRegistrationMetrics.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace
{

using uraft::DisplacementFieldType;
using uraft::VectorType;

/** A 40 x 30 field on a grid with non-unit spacing, an offset origin and a rotated direction, holding
 *  u(p) for each pixel's physical point p. */
DisplacementFieldType::Pointer MakeField(const std::function<VectorType(const itk::Point<double, 2> &)> & u,
                                         double degrees = 25.0)
{
  auto field = DisplacementFieldType::New();
  DisplacementFieldType::SizeType size = { { 40, 30 } };
  field->SetRegions(size);
  const double spacing[2] = { 0.3, 0.5 };
  const double origin[2] = { -4.0, 12.0 };
  field->SetSpacing(spacing);
  field->SetOrigin(origin);
  const double a = degrees * M_PI / 180.0;
  DisplacementFieldType::DirectionType direction;
  direction[0][0] = std::cos(a);
  direction[0][1] = -std::sin(a);
  direction[1][0] = std::sin(a);
  direction[1][1] = std::cos(a);
  field->SetDirection(direction);
  field->Allocate();
  for (itk::ImageRegionIteratorWithIndex<DisplacementFieldType> it(field, field->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    itk::Point<double, 2> p;
    field->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(u(p));
  }
  return field;
}

VectorType Vec(double x, double y)
{
  VectorType v;
  v[0] = static_cast<float>(x);
  v[1] = static_cast<float>(y);
  return v;
}

TEST(EndPointError, ConstantOffset)
{
  const auto truth = MakeField([](const auto & p) { return Vec(0.1 * p[0], std::sin(p[1])); });
  const auto estimated = MakeField([](const auto & p) { return Vec(0.1 * p[0] + 3.0, std::sin(p[1]) - 4.0); });
  const auto s = uraft::EndPointError(estimated, truth);
  EXPECT_NEAR(s.mean, 5.0, 1e-5);
  EXPECT_NEAR(s.rms, 5.0, 1e-5);
  EXPECT_NEAR(s.maximum, 5.0, 1e-5);
  EXPECT_EQ(s.pixels, 40u * 30u);
  EXPECT_NEAR(uraft::MeanEndPointError(estimated, truth), 5.0, 1e-5);
  EXPECT_NEAR(uraft::ResidualMotion(truth, estimated), 5.0, 1e-5);
  EXPECT_NEAR(uraft::MeanEndPointError(truth, truth), 0.0, 1e-12);
}

TEST(EndPointError, IdentityEstimateGivesMeanDisplacement)
{
  const auto truth = MakeField([](const auto & p) { return Vec(0.05 * p[0], -0.02 * p[1]); });
  const auto zero = MakeField([](const auto &) { return Vec(0.0, 0.0); });
  EXPECT_NEAR(uraft::MeanEndPointError(zero, truth), uraft::MeanDisplacementMagnitude(truth), 1e-6);
}

TEST(EndPointError, BorderMarginAndMask)
{
  const auto truth = MakeField([](const auto &) { return Vec(0.0, 0.0); });
  auto estimated = MakeField([](const auto &) { return Vec(0.0, 0.0); });
  // Errors of 2 mm on the outermost ring of pixels only.
  for (itk::ImageRegionIteratorWithIndex<DisplacementFieldType> it(estimated, estimated->GetBufferedRegion());
       !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    if (i[0] == 0 || i[1] == 0 || i[0] == 39 || i[1] == 29)
    {
      it.Set(Vec(0.0, 2.0));
    }
  }
  const double ring = 2.0 * (40 * 30 - 38 * 28) / (40.0 * 30.0);
  EXPECT_NEAR(uraft::MeanEndPointError(estimated, truth), ring, 1e-6);
  uraft::MetricRegion inner;
  inner.borderMargin = 1;
  const auto s = uraft::EndPointError(estimated, truth, inner);
  EXPECT_EQ(s.pixels, 38u * 28u);
  EXPECT_DOUBLE_EQ(s.mean, 0.0);

  // A mask of the left column only: every pixel has the 2 mm error.
  auto mask = uraft::MaskImageType::New();
  mask->CopyInformation(truth);
  mask->SetRegions(truth->GetLargestPossibleRegion());
  mask->Allocate();
  mask->FillBuffer(0);
  for (itk::IndexValueType y = 0; y < 30; ++y)
  {
    mask->SetPixel({ { 0, y } }, 1);
  }
  uraft::MetricRegion left;
  left.mask = mask;
  EXPECT_NEAR(uraft::MeanEndPointError(estimated, truth, left), 2.0, 1e-6);
  left.borderMargin = 1; // excludes the left column: nothing remains
  EXPECT_THROW(uraft::MeanEndPointError(estimated, truth, left), std::invalid_argument);

  inner.borderMargin = 15;
  EXPECT_THROW(uraft::MeanEndPointError(estimated, truth, inner), std::invalid_argument);
}

TEST(EndPointError, RejectsDifferentGrids)
{
  const auto a = MakeField([](const auto &) { return Vec(0.0, 0.0); });
  const auto b = MakeField([](const auto &) { return Vec(0.0, 0.0); }, 0.0);
  EXPECT_THROW(uraft::EndPointError(a, b), std::invalid_argument);
}

TEST(DisplacementMagnitude, Constant)
{
  const auto field = MakeField([](const auto &) { return Vec(-3.0, 4.0); });
  EXPECT_NEAR(uraft::MeanDisplacementMagnitude(field), 5.0, 1e-6);
  EXPECT_NEAR(uraft::DisplacementMagnitude(field).maximum, 5.0, 1e-6);
}

TEST(Jacobian, TranslationHasUnitDeterminantAndNoFolding)
{
  const auto field = MakeField([](const auto &) { return Vec(2.5, -1.0); });
  const auto determinant = uraft::JacobianDeterminant(field);
  for (itk::ImageRegionConstIterator<uraft::ImageType> it(determinant, determinant->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    ASSERT_NEAR(it.Get(), 1.0, 1e-5);
  }
  EXPECT_DOUBLE_EQ(uraft::FoldingPercentage(field), 0.0);
}

TEST(Jacobian, LinearFieldOnRotatedAnisotropicGrid)
{
  // u(p) = A p: the Jacobian of p + u(p) is I + A everywhere; det = 1.1 * 0.7 - 0.2 * 0.05 = 0.76.
  for (const double degrees : { 0.0, 25.0, 90.0 })
  {
    const auto field = MakeField(
      [](const auto & p) { return Vec(0.1 * p[0] + 0.2 * p[1], 0.05 * p[0] - 0.3 * p[1]); }, degrees);
    const auto determinant = uraft::JacobianDeterminant(field);
    for (itk::IndexValueType y = 1; y < 29; ++y)
    {
      for (itk::IndexValueType x = 1; x < 39; ++x)
      {
        ASSERT_NEAR(determinant->GetPixel({ { x, y } }), 0.76, 1e-4) << degrees << " degrees";
      }
    }
  }
}

TEST(Jacobian, FoldingFields)
{
  // Contraction by more than the identity everywhere: det(I + A) = (1 - 2) * 1 = -1.
  // (The one-sided differences of the outermost pixels halve the derivative there, to a determinant of 0.)
  const auto folded = MakeField([](const auto & p) { return Vec(-2.0 * p[0], 0.0); });
  uraft::MetricRegion inner;
  inner.borderMargin = 1;
  EXPECT_DOUBLE_EQ(uraft::FoldingPercentage(folded, inner), 100.0);

  // A narrow, strong bump folds near its flanks only.
  const auto bump = MakeField([](const auto & p) {
    const double dx = p[0] - 0.0;
    const double dy = p[1] - 17.0;
    return Vec(4.0 * std::exp(-(dx * dx + dy * dy) / (2.0 * 1.0)), 0.0);
  });
  const double percentage = uraft::FoldingPercentage(bump);
  EXPECT_GT(percentage, 0.0);
  EXPECT_LT(percentage, 50.0);
}

} // namespace
