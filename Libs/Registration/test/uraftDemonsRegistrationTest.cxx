#include "uraftDemonsRegistration.h"

#include "uraftImageIO.h"
#include "uraftImageSimilarity.h"
#include "uraftRegistrationMetrics.h"
#include "uraftSyntheticImages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

namespace uraft
{
// Test names and messages show the variant's name.
void PrintTo(DemonsVariant variant, std::ostream * os)
{
  *os << ToString(variant);
}
} // namespace uraft

namespace
{

using namespace uraft;
using uraft::synthetic::Grid;

using Case = uraft::synthetic::BumpCase;
using uraft::synthetic::MakeBumpCase;

MetricRegion Inner()
{
  MetricRegion region;
  region.borderMargin = 8;
  return region;
}

struct Errors
{
  double identity;
  double estimated;
};

Errors Evaluate(const Case & c, const DisplacementFieldType * estimated, const char * label)
{
  auto zero = DisplacementFieldType::New();
  zero->CopyInformation(c.truth);
  zero->SetRegions(c.truth->GetLargestPossibleRegion());
  zero->Allocate();
  zero->FillBuffer(VectorType(0.0f));
  const Errors e{ MeanEndPointError(zero, c.truth, Inner()), MeanEndPointError(estimated, c.truth, Inner()) };
  std::cout << label << ": EPE " << e.estimated << " mm, identity " << e.identity << " mm ("
            << 100.0 * e.estimated / e.identity << " %), folding " << FoldingPercentage(estimated) << " %\n";
  return e;
}

class DemonsVariants : public ::testing::TestWithParam<DemonsVariant>
{};

TEST_P(DemonsVariants, RecoverKnownDeformation)
{
  Grid grid;
  const Case c = MakeBumpCase(grid);
  DemonsParameters p;
  p.variant = GetParam();
  const auto field = RegisterWithDemons(c.fixed, c.moving, p);
  ASSERT_TRUE(SameGrid(field, c.fixed));
  const Errors e = Evaluate(c, field, ToString(GetParam()).c_str());
  EXPECT_LT(e.estimated, 0.4 * e.identity);
  EXPECT_LT(FoldingPercentage(field), 0.5);

  // The field aligns the images: the warped moving image correlates better with the fixed one.
  const double before = NormalizedCrossCorrelation(c.fixed, c.moving, Inner());
  const double after = NormalizedCrossCorrelation(c.fixed, uraft::synthetic::Warp(c.moving, field), Inner());
  EXPECT_GT(after, before + 0.5 * (1.0 - before));
}

INSTANTIATE_TEST_SUITE_P(All, DemonsVariants,
                         ::testing::Values(DemonsVariant::Thirion, DemonsVariant::SymmetricForces,
                                           DemonsVariant::Diffeomorphic),
                         [](const auto & info) { return ToString(info.param); });

TEST(DemonsRegistration, ToleratesIndependentNoise)
{
  // Electronic noise that does not move with the tissue, independent in both frames.
  Grid grid;
  Case c = MakeBumpCase(grid);
  std::mt19937 random(3);
  std::normal_distribution<float> noise(0.0f, 8.0f);
  for (auto * image : { c.fixed.GetPointer(), c.moving.GetPointer() })
  {
    for (itk::ImageRegionIterator<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    {
      it.Set(it.Get() + noise(random));
    }
  }
  const auto field = RegisterWithDemons(c.fixed, c.moving);
  const Errors e = Evaluate(c, field, "independent noise");
  EXPECT_LT(e.estimated, 0.4 * e.identity);
}

TEST(DemonsRegistration, NaNPixelsAreBackground)
{
  // A strip of NaN (outside an ultrasound sector, say) neither spreads into the field nor stops the registration.
  Grid grid;
  Case c = MakeBumpCase(grid);
  const auto size = c.fixed->GetLargestPossibleRegion().GetSize();
  for (auto * image : { c.fixed.GetPointer(), c.moving.GetPointer() })
  {
    for (itk::ImageRegionIterator<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    {
      if (it.GetIndex()[0] < 3 || it.GetIndex()[0] >= static_cast<long>(size[0]) - 3)
      {
        it.Set(std::numeric_limits<float>::quiet_NaN());
      }
    }
  }
  const auto field = RegisterWithDemons(c.fixed, c.moving);
  for (itk::ImageRegionConstIterator<DisplacementFieldType> it(field, field->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    ASSERT_TRUE(std::isfinite(it.Get()[0]) && std::isfinite(it.Get()[1])) << "at " << it.GetIndex();
  }
  const Errors e = Evaluate(c, field, "NaN border");
  EXPECT_LT(e.estimated, 0.4 * e.identity);
}

TEST(DemonsRegistration, FieldIsInMillimetres)
{
  // The same pixels on grids of 0.3 mm and 1.1 mm: the displacement in pixels agrees, in mm it scales.
  Grid fine;
  Grid coarse;
  coarse.spacing[0] = coarse.spacing[1] = 1.1;
  const Case a = MakeBumpCase(fine);
  auto fixedCoarse = ImageType::New();
  fixedCoarse->Graft(a.fixed);
  fixedCoarse->SetSpacing(coarse.spacing);
  auto movingCoarse = ImageType::New();
  movingCoarse->Graft(a.moving);
  movingCoarse->SetSpacing(coarse.spacing);

  DemonsParameters p;
  const auto fieldFine = RegisterWithDemons(a.fixed, a.moving, p);
  const auto fieldCoarse = RegisterWithDemons(fixedCoarse, movingCoarse, p);
  const double ratio = 1.1 / 0.3;
  double sumFine = 0.0;
  double sumDifference = 0.0;
  for (itk::ImageRegionConstIteratorWithIndex<DisplacementFieldType> it(fieldFine, fieldFine->GetBufferedRegion());
       !it.IsAtEnd(); ++it)
  {
    const VectorType scaled = fieldCoarse->GetPixel(it.GetIndex()) / ratio;
    sumFine += it.Get().GetNorm();
    sumDifference += (scaled - it.Get()).GetNorm();
  }
  std::cout << "relative difference of the fields in pixels: " << sumDifference / sumFine << "\n";
  EXPECT_LT(sumDifference / sumFine, 0.05);
  EXPECT_GT(MeanDisplacementMagnitude(fieldFine), 0.3);
}

TEST(DemonsRegistration, RotatedAnisotropicGrid)
{
  Grid grid;
  grid.degrees = 30.0;
  grid.spacing[1] = 0.35;
  const Case c = MakeBumpCase(grid);
  const auto field = RegisterWithDemons(c.fixed, c.moving);
  ASSERT_TRUE(SameGrid(field, c.fixed));
  const Errors e = Evaluate(c, field, "rotated anisotropic grid");
  EXPECT_LT(e.estimated, 0.4 * e.identity);
}

TEST(DemonsRegistration, MovingOnAnotherGrid)
{
  // The moving image comes on a larger, rotated grid of its own and is resampled onto the fixed grid first.
  Grid grid;
  const Case c = MakeBumpCase(grid);
  Grid other = grid;
  other.nx = 190;
  other.ny = 190;
  other.degrees = 10.0;
  other.spacing[0] = 0.27;
  other.origin[0] = grid.origin[0] - 3.0;
  other.origin[1] = grid.origin[1] - 8.0;
  auto movingElsewhere = uraft::synthetic::Allocate<ImageType>(other);
  movingElsewhere = ResampleOntoGrid(c.moving, movingElsewhere);
  const auto field = RegisterWithDemons(c.fixed, movingElsewhere);
  ASSERT_TRUE(SameGrid(field, c.fixed));
  const Errors e = Evaluate(c, field, "moving on another grid");
  EXPECT_LT(e.estimated, 0.4 * e.identity);
}

TEST(DemonsRegistration, InitialFieldAndProgress)
{
  Grid grid;
  const Case c = MakeBumpCase(grid);
  DemonsParameters p;
  p.initialField = c.truth;
  p.iterations = { 5, 5 };
  std::vector<float> progress;
  auto observer = itk::CStyleCommand::New();
  observer->SetClientData(&progress);
  observer->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress());
  });
  const auto field = RegisterWithDemons(c.fixed, c.moving, p, observer);
  const Errors e = Evaluate(c, field, "initial field");
  EXPECT_LT(e.estimated, 0.3 * e.identity);
  ASSERT_GE(progress.size(), 10u);
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  for (std::size_t i = 1; i < progress.size(); ++i)
  {
    EXPECT_GE(progress[i] + 1e-6f, progress[i - 1]) << i;
  }

  // The initial field is used: one iteration per level from the truth stays near it, from zero it does not.
  p.iterations = { 1, 1 };
  const Errors fromTruth = Evaluate(c, RegisterWithDemons(c.fixed, c.moving, p), "one iteration from the truth");
  p.initialField = nullptr;
  const Errors fromZero = Evaluate(c, RegisterWithDemons(c.fixed, c.moving, p), "one iteration from zero");
  EXPECT_LT(fromTruth.estimated, 0.5 * fromZero.estimated)
    << "from the truth " << fromTruth.estimated << ", from zero " << fromZero.estimated;
}

TEST(DemonsRegistration, RejectsBadParameters)
{
  Grid grid;
  grid.nx = grid.ny = 32;
  const auto image = uraft::synthetic::MakeSpeckleImage(grid);
  DemonsParameters p;
  p.iterations.clear();
  EXPECT_THROW(RegisterWithDemons(image, image, p), std::invalid_argument);
  p.iterations = { 1, 1, 1, 1, 1, 1 };
  EXPECT_THROW(RegisterWithDemons(image, image, p), std::invalid_argument);
  EXPECT_THROW(RegisterWithDemons(nullptr, image), std::invalid_argument);
  EXPECT_EQ(DemonsVariantFromString("symmetricDemons"), DemonsVariant::SymmetricForces);
  EXPECT_THROW(DemonsVariantFromString("uraft"), std::invalid_argument);
}

} // namespace
