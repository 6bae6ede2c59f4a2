// The full-resolution refinement of a displacement field (dense inverse search): accuracy from a
// coarse start, the physical convention on a rotated anisotropic grid, a gain change, and errors.

#include "uraftFieldRefinement.h"

#include "uraftImageIO.h"
#include "uraftRegistrationMetrics.h"
#include "uraftSyntheticImages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace
{

using namespace uraft;

/** A field of one physical vector on `grid`. */
DisplacementFieldType::Pointer
UniformField(const itk::ImageBase<2> * grid, double x, double y)
{
  auto field = DisplacementFieldType::New();
  field->CopyInformation(grid);
  field->SetRegions(grid->GetLargestPossibleRegion());
  field->Allocate();
  VectorType u;
  u[0] = static_cast<float>(x);
  u[1] = static_cast<float>(y);
  field->FillBuffer(u);
  return field;
}

/** Sum of two fields on one grid. */
DisplacementFieldType::Pointer
Add(const DisplacementFieldType * a, const DisplacementFieldType * b)
{
  auto sum = UniformField(a, 0.0, 0.0);
  const auto count = a->GetBufferedRegion().GetNumberOfPixels();
  for (size_t i = 0; i < count; ++i)
  {
    sum->GetBufferPointer()[i] = a->GetBufferPointer()[i] + b->GetBufferPointer()[i];
  }
  return sum;
}

struct Pair
{
  ImageType::Pointer fixed, moving;
  DisplacementFieldType::Pointer truth;
};

/** fixed(x) = moving(x + u(x)) for a smooth bump u of about two pixels at its peak. */
Pair
BumpPair(const synthetic::Grid & grid)
{
  Pair pair;
  pair.moving = synthetic::MakeSpeckleImage(grid);
  const auto centre = synthetic::Centre(pair.moving);
  const double c[2] = { centre[0], centre[1] };
  const double amplitude[2] = { 2.0 * grid.spacing[0], -1.5 * grid.spacing[1] };
  pair.truth = synthetic::MakeBumpField(pair.moving, c, amplitude, 0.3 * grid.nx * grid.spacing[0]);
  pair.fixed = synthetic::Warp(pair.moving, pair.truth);
  return pair;
}

const MetricRegion Interior{ nullptr, 8 };

/** Each refinement with its default settings. */
class FieldRefinementTest : public ::testing::TestWithParam<FieldRefinement>
{
protected:
  DisplacementFieldType::Pointer Refine(const ImageType * fixed, const ImageType * moving,
                                        const DisplacementFieldType * field) const
  {
    FieldRefinementParameters parameters;
    parameters.method = GetParam();
    return RefineDisplacementField(fixed, moving, field, parameters);
  }
};

} // namespace

TEST_P(FieldRefinementTest, RecoversSubPixelDetailACoarseFieldMisses)
{
  const auto pair = BumpPair({});
  // The start misses the bump and carries a constant error of about 0.6 pixels.
  const auto start = UniformField(pair.fixed, 0.15, 0.1);
  const double before = MeanEndPointError(start, pair.truth, Interior);
  const auto refined = Refine(pair.fixed, pair.moving, start);
  const double after = MeanEndPointError(refined, pair.truth, Interior);
  EXPECT_TRUE(SameGrid(refined, pair.fixed));
  EXPECT_LT(after, 0.25 * before) << before << " -> " << after << " mm";
}

TEST_P(FieldRefinementTest, KeepsAGoodFieldAndAStillPairStill)
{
  const auto pair = BumpPair({});
  const auto kept = Refine(pair.fixed, pair.moving, pair.truth);
  EXPECT_LT(MeanEndPointError(kept, pair.truth, Interior), 0.1 * 0.3); // a tenth of a pixel

  const auto still = Refine(pair.moving, pair.moving, UniformField(pair.moving, 0.0, 0.0));
  EXPECT_LT(MeanDisplacementMagnitude(still, Interior), 0.02 * 0.3);
}

TEST_P(FieldRefinementTest, WorksInMillimetresOnARotatedAnisotropicGrid)
{
  synthetic::Grid grid;
  grid.degrees = 35.0;
  grid.spacing[0] = 0.2;
  grid.spacing[1] = 0.45;
  const auto pair = BumpPair(grid);
  const auto start = UniformField(pair.fixed, 0.0, 0.0);
  const double before = MeanEndPointError(start, pair.truth, Interior);
  const auto refined = Refine(pair.fixed, pair.moving, start);
  EXPECT_LT(MeanEndPointError(refined, pair.truth, Interior), 0.3 * before);
}

TEST_P(FieldRefinementTest, IgnoresAGainChange)
{
  const auto pair = BumpPair({});
  const auto brighter = synthetic::MakeSpeckleImage({}); // pair.moving's pixels, then a gain and an offset
  for (size_t i = 0; i < brighter->GetBufferedRegion().GetNumberOfPixels(); ++i)
  {
    brighter->GetBufferPointer()[i] = 1.6F * brighter->GetBufferPointer()[i] + 20.0F;
  }
  const auto start = UniformField(pair.fixed, 0.15, 0.1);
  const double before = MeanEndPointError(start, pair.truth, Interior);
  const auto refined = Refine(pair.fixed, brighter, start);
  EXPECT_LT(MeanEndPointError(refined, pair.truth, Interior), 0.3 * before);
}

TEST_P(FieldRefinementTest, LeavesItsInputsUntouched)
{
  const auto pair = BumpPair({});
  const auto fixedCopy = synthetic::Warp(pair.moving, pair.truth); // the same pixels as pair.fixed
  const auto movingCopy = synthetic::MakeSpeckleImage({});
  const auto start = UniformField(pair.fixed, 0.15, 0.1);
  Refine(pair.fixed, pair.moving, start);
  const auto count = pair.fixed->GetBufferedRegion().GetNumberOfPixels();
  EXPECT_TRUE(std::equal(pair.fixed->GetBufferPointer(), pair.fixed->GetBufferPointer() + count,
                         fixedCopy->GetBufferPointer()));
  EXPECT_TRUE(std::equal(pair.moving->GetBufferPointer(), pair.moving->GetBufferPointer() + count,
                         movingCopy->GetBufferPointer()));
  EXPECT_LT(MeanEndPointError(start, UniformField(pair.fixed, 0.15, 0.1)), 1e-9);
}

TEST_P(FieldRefinementTest, SizesMustAgree)
{
  const auto pair = BumpPair({});
  synthetic::Grid smaller;
  smaller.nx = 64;
  const auto other = synthetic::MakeSpeckleImage(smaller);
  EXPECT_THROW(Refine(pair.fixed, other, pair.truth), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(EachRefinement, FieldRefinementTest,
                         ::testing::Values(FieldRefinement::DenseInverseSearch),
                         [](const auto &) { return "DenseInverseSearch"; });

TEST(FieldRefinement, DenseInverseSearchKeepsALargeMotionItStartsFrom)
{
  // 24 and -14 pixels, beyond a pyramid of 128-pixel frames: the start (x then y, in mm on a rotated grid) is
  // what DIS tries at every level, and where it matches it stays.
  synthetic::Grid grid;
  grid.degrees = 30.0;
  const auto moving = synthetic::MakeSpeckleImage(grid);
  const auto truth = UniformField(moving, 24 * grid.spacing[0], -14 * grid.spacing[1]);
  const auto fixed = synthetic::Warp(moving, truth);
  FieldRefinementParameters parameters; // dense inverse search
  const auto kept = RefineDisplacementField(fixed, moving, truth, parameters);
  const MetricRegion inside{ nullptr, 30 }; // where x + u(x) lies in the moving image
  EXPECT_LT(MeanEndPointError(kept, truth, inside), 0.1 * grid.spacing[0]);
}

TEST(FieldRefinement, DenseInverseSearchRunsTheGradientDescentIterationsItIsGiven)
{
  // From a start 0.1 mm off the truth, the preset's 25 iterations and the default 8 both find the bump, by
  // different paths.
  const auto pair = BumpPair({});
  const auto start = Add(pair.truth, UniformField(pair.fixed, 0.1, 0.0));
  FieldRefinementParameters parameters;
  const MetricRegion interior{ nullptr, 8 };
  const auto withDefault = RefineDisplacementField(pair.fixed, pair.moving, start, parameters);
  parameters.denseInverseSearch.gradientDescentIterations = 0;
  const auto withPreset = RefineDisplacementField(pair.fixed, pair.moving, start, parameters);
  EXPECT_GT(MeanEndPointError(withDefault, withPreset), 1e-5);
  for (const auto * refined : { withDefault.GetPointer(), withPreset.GetPointer() })
  {
    EXPECT_LT(MeanEndPointError(refined, pair.truth, interior), 0.5 * MeanEndPointError(start, pair.truth, interior));
  }
}

TEST(FieldRefinement, NoneReturnsTheField)
{
  const auto pair = BumpPair({});
  const auto start = Add(pair.truth, UniformField(pair.fixed, 0.1, 0.0));
  FieldRefinementParameters parameters;
  parameters.method = FieldRefinement::None;
  EXPECT_LT(MeanEndPointError(RefineDisplacementField(pair.fixed, pair.moving, start, parameters), start), 1e-6);
}

TEST(FieldRefinement, NamesAndSettingsAreChecked)
{
  for (const auto refinement :
       { FieldRefinement::None, FieldRefinement::DenseInverseSearch, FieldRefinement::Automatic })
  {
    EXPECT_EQ(ParseFieldRefinement(ToString(refinement)), refinement);
  }
  EXPECT_THROW(ParseFieldRefinement("demons"), std::invalid_argument);
  EXPECT_THROW(ParseFieldRefinement("variational"), std::invalid_argument);
  for (const char * preset : { "ultrafast", "fast", "medium" })
  {
    EXPECT_EQ(DenseInverseSearchPresetName(ParseDenseInverseSearchPreset(preset)), preset);
  }
  EXPECT_THROW(ParseDenseInverseSearchPreset("fine"), std::invalid_argument);
  const auto parsed = ParseFieldRefinementParameters("dis", "fast");
  EXPECT_EQ(parsed.method, FieldRefinement::DenseInverseSearch);
  EXPECT_EQ(DenseInverseSearchPresetName(parsed.denseInverseSearch.preset), "fast");
  EXPECT_THROW(ParseFieldRefinementParameters("dis", "fine"), std::invalid_argument);

  const auto pair = BumpPair({});
  FieldRefinementParameters parameters;
  parameters.denseInverseSearch.preset = 3;
  EXPECT_THROW(RefineDisplacementField(pair.fixed, pair.moving, pair.truth, parameters), std::invalid_argument);
  EXPECT_NE(Describe(parameters).find("dis (preset 3"), std::string::npos) << Describe(parameters);
  parameters.denseInverseSearch.preset = 2;
  EXPECT_NE(Describe(parameters).find("gradient-descent iterations 8)"), std::string::npos) << Describe(parameters);
  parameters.denseInverseSearch.gradientDescentIterations = 0;
  EXPECT_NE(Describe(parameters).find("gradient-descent iterations of the preset)"), std::string::npos);
  parameters.denseInverseSearch.gradientDescentIterations = -1;
  EXPECT_THROW(RefineDisplacementField(pair.fixed, pair.moving, pair.truth, parameters), std::invalid_argument);

  synthetic::Grid tiny; // below the 16 x 16 that dense inverse search needs
  tiny.nx = 12;
  tiny.ny = 40;
  const auto image = synthetic::MakeSpeckleImage(tiny);
  EXPECT_THROW(RefineDisplacementField(image, image, UniformField(image, 0.0, 0.0), FieldRefinementParameters{}),
               std::invalid_argument);
}

TEST_P(FieldRefinementTest, AcceptsTheFiltersSmallestAndOddSizes)
{
  // From the filter's 16 x 16 minimum up, whatever pyramid each size allows; a still pair stays still.
  for (const auto & size : std::vector<std::pair<unsigned, unsigned>>{ { 16, 16 }, { 16, 45 }, { 45, 17 }, { 17, 300 } })
  {
    synthetic::Grid grid;
    grid.nx = size.first;
    grid.ny = size.second;
    const auto image = synthetic::MakeSpeckleImage(grid);
    const auto refined = Refine(image, image, UniformField(image, 0.0, 0.0));
    EXPECT_TRUE(SameGrid(refined, image));
    EXPECT_LT(MeanDisplacementMagnitude(refined), 0.02 * 0.3) << size.first << " x " << size.second;
  }
}
