// Accuracy of the shipped U-RAFT model through the ITK filter, against known motion and against ITK's
// diffeomorphic demons. Labelled ModelQuality: these are the model's acceptance targets.

#include "itkURAFTImageRegistrationFilter.h"

#include "uraftDemonsRegistration.h"
#include "uraftRegistrationMetrics.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSyntheticImages.h"

#include <gtest/gtest.h>

#include <iostream>

namespace
{

using namespace uraft;
using FilterType = itk::URAFTImageRegistrationFilter<ImageType, ImageType, DisplacementFieldType>;

std::shared_ptr<FlowEstimator>
ShippedModel()
{
  static std::shared_ptr<FlowEstimator> estimator = [] {
    try
    {
      return std::make_shared<FlowEstimator>(LoadModel(DefaultModelPath()));
    }
    catch (const std::exception &)
    {
      return std::shared_ptr<FlowEstimator>();
    }
  }();
  return estimator;
}

#define REQUIRE_SHIPPED_MODEL()                                                                                    \
  if (!ShippedModel())                                                                                              \
  {                                                                                                                 \
    GTEST_SKIP() << "no shipped model under share/URAFT/Models";                                                   \
  }

DisplacementFieldType::Pointer
Register(const ImageType * fixed, const ImageType * moving,
         FieldRefinement refinement = FieldRefinementParameters{}.method)
{
  auto filter = FilterType::New();
  filter->SetFixedImage(fixed);
  filter->SetMovingImage(moving);
  URAFTSettings settings;
  settings.fieldRefinement.method = refinement;
  settings.threads = 2;
  filter->SetSettings(settings);
  filter->SetFlowEstimator(ShippedModel());
  filter->Update();
  return filter->GetOutput();
}

struct PairErrors
{
  double uraft = 0.0;  ///< mean EPE (mm) of the filter
  double demons = 0.0; ///< of ITK's diffeomorphic demons
};

/** Both methods on three simulated breathing pairs (lung, liver, lung; seeds never used in training), each the
 *  frame farthest from the reference breathing state registered to the reference. */
PairErrors
BreathingPairErrors(FieldRefinement refinement)
{
  PairErrors errors;
  for (std::uint64_t seed : { 901u, 902u, 903u })
  {
    RespiratorySimulationParameters parameters;
    parameters.width = 128;
    parameters.height = 128;
    parameters.numberOfFrames = 9;
    parameters.frameRate = 4.0;
    parameters.respirationRate = 13.7;
    parameters.amplitude = 2.5;
    parameters.outOfPlane = 0.1;
    parameters.seed = seed;
    parameters.tissue = seed % 2 ? Tissue::Lung : Tissue::Liver;
    const auto simulation = SimulateRespiratoryUltrasound(parameters);
    size_t frame = 1;
    for (size_t i = 1; i < simulation.breathing.size(); ++i)
    {
      if (std::abs(simulation.breathing[i] - simulation.breathing[0]) >
          std::abs(simulation.breathing[frame] - simulation.breathing[0]))
      {
        frame = i;
      }
    }
    const auto * fixed = simulation.sequence.frames[0].GetPointer();
    const auto * moving = simulation.sequence.frames[frame].GetPointer();
    const auto * truth = simulation.groundTruth.fields[frame].GetPointer();
    MetricRegion region;
    region.borderMargin = 8;
    errors.uraft += EndPointError(Register(fixed, moving, refinement), truth, region).mean / 3.0;
    errors.demons += EndPointError(RegisterWithDemons(fixed, moving), truth, region).mean / 3.0;
  }
  return errors;
}

} // namespace

TEST(URAFTModelQuality, FilterIdentityPairGivesANearZeroField)
{
  REQUIRE_SHIPPED_MODEL();
  synthetic::Grid grid;
  const auto image = synthetic::MakeSpeckleImage(grid);
  const auto field = Register(image, image);
  std::cout << "identity pair: mean displacement " << MeanDisplacementMagnitude(field) << " mm\n";
  EXPECT_LT(MeanDisplacementMagnitude(field), 0.3 * grid.spacing[0]);
}

TEST(URAFTModelQuality, FilterRecoversATranslationAndASmoothDeformation)
{
  REQUIRE_SHIPPED_MODEL();
  synthetic::Grid grid;
  const auto moving = synthetic::MakeSpeckleImage(grid);
  // Translation of (0.9, -0.6) mm: fixed(x) = moving(x + t).
  const double anywhere[2] = { 0.0, 0.0 };
  const double shift[2] = { 0.9, -0.6 };
  const auto translation = synthetic::MakeBumpField(moving, anywhere, shift, 1e9);
  const auto translated = synthetic::Warp(moving, translation);
  MetricRegion region;
  region.borderMargin = 12;
  const auto translationError = EndPointError(Register(translated, moving), translation, region);
  EXPECT_LT(translationError.mean, 0.25 * std::hypot(shift[0], shift[1]));

  const auto centre = synthetic::Centre(moving);
  const double c[2] = { centre[0], centre[1] };
  const double amplitude[2] = { 1.2, 1.8 };
  const auto bump = synthetic::MakeBumpField(moving, c, amplitude, 6.0);
  const auto deformed = synthetic::Warp(moving, bump);
  const auto identity = EndPointError(synthetic::MakeBumpField(moving, c, anywhere, 6.0), bump, region).mean;
  const auto error = EndPointError(Register(deformed, moving), bump, region).mean;
  std::cout << "translation of " << std::hypot(shift[0], shift[1]) << " mm: EPE " << translationError.mean
            << " mm; bump: EPE " << error << " mm (identity " << identity << " mm)\n";
  EXPECT_LT(error, 0.4 * identity) << "identity EPE " << identity;
}

TEST(URAFTModelQuality, FilterBeatsDiffeomorphicDemonsOnSimulatedUltrasound)
{
  REQUIRE_SHIPPED_MODEL();
  const auto errors = BreathingPairErrors(FieldRefinementParameters{}.method);
  std::cout << "breathing pairs: U-RAFT " << errors.uraft << " mm, diffeomorphic demons " << errors.demons << " mm\n";
  EXPECT_LT(errors.uraft, errors.demons);
}

TEST(URAFTModelQuality, NetworkAloneBeatsDiffeomorphicDemonsOnSimulatedUltrasound)
{
  REQUIRE_SHIPPED_MODEL();
  const auto errors = BreathingPairErrors(FieldRefinement::None); // the network and its residual passes
  std::cout << "breathing pairs: U-RAFT's network alone " << errors.uraft << " mm, diffeomorphic demons "
            << errors.demons << " mm\n";
  EXPECT_LT(errors.uraft, errors.demons);
}
