// Accuracy of the shipped U-RAFT model through the ITK filter, against known motion and against ITK's
// diffeomorphic demons. Labelled ModelQuality: these are the model's acceptance targets. Every case also runs a
// control, the same network untrained (so that a refinement starts from next to nothing): a figure the control
// reaches as well measures the refinement, not the model.
//
// URAFTModelQuality.* pin today's figures (Docs/Results.md) with a small margin and run in the default preset.
// URAFTNetworkAcceptance.* ask the shipped model to beat its untrained control clearly where the pipeline refines
// its field; they fail today and run only in the model-quality preset.

#include "itkURAFTImageRegistrationFilter.h"

#include "uraftDemonsRegistration.h"
#include "uraftRegistrationMetrics.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSyntheticImages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

namespace
{

using namespace uraft;
using FilterType = itk::URAFTImageRegistrationFilter<ImageType, ImageType, DisplacementFieldType>;

/** A control is "clearly worse" when its error is at least this many times the shipped model's. */
constexpr double ClearlyWorse = 1.25;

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

/** The shipped model's architecture and inference settings with freshly initialised weights. */
std::shared_ptr<FlowEstimator>
UntrainedModel()
{
  static std::shared_ptr<FlowEstimator> estimator = [] {
    torch::manual_seed(0);
    return std::make_shared<FlowEstimator>(UntrainedCopy(ShippedModel()->GetModel()));
  }();
  return estimator;
}

#define REQUIRE_SHIPPED_MODEL()                                                                                    \
  if (!ShippedModel())                                                                                              \
  {                                                                                                                 \
    GTEST_SKIP() << "no shipped model under share/URAFT/Models";                                                   \
  }

/** How a case is registered: the pipeline's default, or the network alone (with its fine update). */
URAFTSettings
Settings(FieldRefinement refinement, bool calibrate = true)
{
  URAFTSettings settings;
  settings.fieldRefinement.method = refinement;
  settings.zeroMotionCalibration = calibrate;
  settings.threads = 2;
  return settings;
}

const URAFTSettings Pipeline = Settings(FieldRefinementParameters{}.method);
const URAFTSettings NetworkAlone = Settings(FieldRefinement::None);

DisplacementFieldType::Pointer
Register(const ImageType * fixed, const ImageType * moving, const URAFTSettings & settings,
         const std::shared_ptr<FlowEstimator> & estimator)
{
  auto filter = FilterType::New();
  filter->SetFixedImage(fixed);
  filter->SetMovingImage(moving);
  filter->SetSettings(settings);
  filter->SetFlowEstimator(estimator);
  filter->Update();
  return filter->GetOutput();
}

/** A case's error (any unit) for the shipped model and for its untrained control. */
struct Measured
{
  double shipped = 0.0;
  double control = 0.0;
  bool ControlClearlyWorse() const { return control >= ClearlyWorse * shipped; }
};

std::ostream &
operator<<(std::ostream & os, const Measured & m)
{
  return os << "shipped " << m.shipped << ", untrained control " << m.control;
}

template <typename Error>
Measured
Measure(const Error & error)
{
  return { error(ShippedModel()), error(UntrainedModel()) };
}

/** Checks that the control is clearly worse, and says so when it is not. */
void
ExpectControlClearlyWorse(const Measured & m, const std::string & what)
{
  EXPECT_TRUE(m.ControlClearlyWorse())
    << what << ": the untrained network does as well (" << m
    << "), so this case cannot tell the shipped model from an untrained one";
}

/** The image times (1 + sigma n), n standard normal, a fresh realisation of multiplicative noise. */
ImageType::Pointer
WithSpeckleNoise(const ImageType * image, double sigma, unsigned seed)
{
  auto noisy = ImageType::New();
  noisy->CopyInformation(image);
  noisy->SetRegions(image->GetLargestPossibleRegion());
  noisy->Allocate();
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  const auto count = image->GetLargestPossibleRegion().GetNumberOfPixels();
  for (itk::SizeValueType i = 0; i < count; ++i)
  {
    noisy->GetBufferPointer()[i] =
      static_cast<float>(image->GetBufferPointer()[i] * std::max(0.0, 1.0 + sigma * normal(random)));
  }
  return noisy;
}

struct TranslationCase
{
  ImageType::Pointer fixed, moving;
  DisplacementFieldType::Pointer truth;
};

/** A speckle-like image translated by (0.9, -0.6) mm: fixed(x) = moving(x + t). */
TranslationCase
Translation()
{
  synthetic::Grid grid;
  TranslationCase c;
  c.moving = synthetic::MakeSpeckleImage(grid);
  const double anywhere[2] = { 0.0, 0.0 };
  const double shift[2] = { 0.9, -0.6 };
  c.truth = synthetic::MakeBumpField(c.moving, anywhere, shift, 1e9);
  c.fixed = synthetic::Warp(c.moving, c.truth);
  return c;
}

/** The same image deformed by a Gaussian bump of (1.2, 1.8) mm. */
TranslationCase
Bump()
{
  synthetic::Grid grid;
  TranslationCase c;
  c.moving = synthetic::MakeSpeckleImage(grid);
  const auto centre = synthetic::Centre(c.moving);
  const double position[2] = { centre[0], centre[1] };
  const double amplitude[2] = { 1.2, 1.8 };
  c.truth = synthetic::MakeBumpField(c.moving, position, amplitude, 6.0);
  c.fixed = synthetic::Warp(c.moving, c.truth);
  return c;
}

double
MeanError(const TranslationCase & c, const URAFTSettings & settings, const std::shared_ptr<FlowEstimator> & estimator)
{
  MetricRegion region;
  region.borderMargin = 12;
  return EndPointError(Register(c.fixed, c.moving, settings, estimator), c.truth, region).mean;
}

/** Three simulated breathing pairs (lung, liver, lung; seeds never used in training), each the frame farthest from
 *  the reference breathing state registered to the reference. */
struct BreathingPair
{
  ImageType::Pointer fixed, moving;
  DisplacementFieldType::Pointer truth;
};

const std::vector<BreathingPair> &
BreathingPairs()
{
  static const std::vector<BreathingPair> pairs = [] {
    std::vector<BreathingPair> result;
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
      result.push_back({ simulation.sequence.frames[0], simulation.sequence.frames[frame],
                         simulation.groundTruth.fields[frame] });
    }
    return result;
  }();
  return pairs;
}

MetricRegion
BreathingRegion()
{
  MetricRegion region;
  region.borderMargin = 8;
  return region;
}

/** Mean EPE (mm) over the breathing pairs. */
double
BreathingError(const URAFTSettings & settings, const std::shared_ptr<FlowEstimator> & estimator)
{
  double error = 0.0;
  for (const auto & pair : BreathingPairs())
  {
    error += EndPointError(Register(pair.fixed, pair.moving, settings, estimator), pair.truth, BreathingRegion()).mean;
  }
  return error / static_cast<double>(BreathingPairs().size());
}

double
DemonsBreathingError()
{
  double error = 0.0;
  for (const auto & pair : BreathingPairs())
  {
    error += EndPointError(RegisterWithDemons(pair.fixed, pair.moving), pair.truth, BreathingRegion()).mean;
  }
  return error / static_cast<double>(BreathingPairs().size());
}

} // namespace

TEST(URAFTModelQuality, IdentityPairWithoutTheCalibrationGivesASmallField)
{
  // Without the zero-motion calibration, which would subtract this very estimate, and without a refinement, which
  // would find nothing to move: what the network itself answers for a still pair.
  REQUIRE_SHIPPED_MODEL();
  synthetic::Grid grid;
  const auto image = synthetic::MakeSpeckleImage(grid);
  const auto raw = Settings(FieldRefinement::None, /*calibrate=*/false);
  const auto shipped = MeanDisplacementMagnitude(Register(image, image, raw, ShippedModel())) / grid.spacing[0];
  std::cout << "identity pair, network alone, no calibration: mean |u| " << shipped << " px\n";
  EXPECT_LT(shipped, 0.06); // today's 0.044 px (Docs/Results.md); the network-accuracy target is 0.02 px
}

TEST(URAFTModelQuality, StillPairWithNewSpeckleGivesASmallField)
{
  // The same frame with a second realisation of multiplicative noise: still, but not the image the calibration
  // registered to itself, so the calibration cannot make the answer zero by construction.
  REQUIRE_SHIPPED_MODEL();
  synthetic::Grid grid;
  const auto image = synthetic::MakeSpeckleImage(grid);
  const auto noisy = WithSpeckleNoise(image, 0.1, 17);
  const auto still = Measure([&](const auto & estimator) {
    return MeanDisplacementMagnitude(Register(image, noisy, NetworkAlone, estimator)) / grid.spacing[0];
  });
  std::cout << "still pair, new speckle, network alone: mean |u| (px) " << still << "\n";
  EXPECT_LT(still.shipped, 0.045); // today's 0.035 px
  ExpectControlClearlyWorse(still, "still pair with new speckle, network alone");
}

TEST(URAFTModelQuality, NetworkAloneRecoversATranslationAndASmoothDeformation)
{
  // Today's figures: 0.039 mm on the translation, 0.047 mm on the bump (untrained: 1.06 and 0.58 mm). The bump
  // (6 px within 20 px) is the one case where the fine update does worse than the two residual passes it
  // replaced (0.068 and 0.039 mm); its training fields are smoother.
  REQUIRE_SHIPPED_MODEL();
  const auto translation = Translation();
  const auto t = Measure([&](const auto & estimator) { return MeanError(translation, NetworkAlone, estimator); });
  const auto bump = Bump();
  const auto b = Measure([&](const auto & estimator) { return MeanError(bump, NetworkAlone, estimator); });
  std::cout << "network alone: translation of 1.08 mm, EPE (mm) " << t << "; bump, EPE (mm) " << b << "\n";
  EXPECT_LT(t.shipped, 0.05);
  EXPECT_LT(b.shipped, 0.055);
  ExpectControlClearlyWorse(t, "translation, network alone");
  ExpectControlClearlyWorse(b, "bump, network alone");
}

TEST(URAFTModelQuality, PipelineRecoversATranslationAndASmoothDeformation)
{
  REQUIRE_SHIPPED_MODEL();
  const auto translation = Translation();
  const auto t = Measure([&](const auto & estimator) { return MeanError(translation, Pipeline, estimator); });
  const auto bump = Bump();
  const auto b = Measure([&](const auto & estimator) { return MeanError(bump, Pipeline, estimator); });
  std::cout << "pipeline: translation of 1.08 mm, EPE (mm) " << t << "; bump, EPE (mm) " << b << "\n";
  EXPECT_LT(t.shipped, 0.004); // today's 0.0033 and 0.039 mm (Docs/Results.md); the untrained network's field,
  EXPECT_LT(b.shipped, 0.045); // refined, does as well (URAFTNetworkAcceptance)
}

TEST(URAFTModelQuality, NetworkAloneBeatsDiffeomorphicDemonsOnSimulatedUltrasound)
{
  REQUIRE_SHIPPED_MODEL();
  const auto network = Measure([](const auto & estimator) { return BreathingError(NetworkAlone, estimator); });
  const double demons = DemonsBreathingError();
  std::cout << "breathing pairs, network alone: EPE (mm) " << network
            << "; diffeomorphic demons " << demons << " mm\n";
  EXPECT_LT(network.shipped, 0.06); // today's 0.046 mm, below the 0.074 of the DIS refinement
  EXPECT_LT(network.shipped, demons);
  ExpectControlClearlyWorse(network, "breathing pairs, network alone");
}

TEST(URAFTModelQuality, PipelineBeatsDiffeomorphicDemonsOnSimulatedUltrasound)
{
  REQUIRE_SHIPPED_MODEL();
  const double pipeline = BreathingError(Pipeline, ShippedModel());
  const double demons = DemonsBreathingError();
  std::cout << "breathing pairs, pipeline: EPE " << pipeline << " mm; diffeomorphic demons " << demons << " mm\n";
  EXPECT_LT(pipeline, 0.06); // today's 0.046 mm, the fine update's (128-pixel pairs); 0.074 with the DIS refinement
  EXPECT_LT(pipeline, 0.6 * demons);
  // The refinement alone, from the untrained network's field, does not get there on these larger motions.
  const double control = BreathingError(Pipeline, UntrainedModel());
  std::cout << "breathing pairs, pipeline over the untrained network: EPE " << control << " mm\n";
  ExpectControlClearlyWorse({ pipeline, control }, "breathing pairs, pipeline");
}

TEST(URAFTNetworkAcceptance, PipelineOwesItsAccuracyToTheNetwork)
{
  // The pipeline refines the network's field; a trained network must leave the refinement clearly less to do than
  // an untrained one. Not yet true (the network-accuracy work): DIS alone reaches nearly the same figures.
  REQUIRE_SHIPPED_MODEL();
  const auto translation = Translation();
  const auto t = Measure([&](const auto & estimator) { return MeanError(translation, Pipeline, estimator); });
  const auto bump = Bump();
  const auto b = Measure([&](const auto & estimator) { return MeanError(bump, Pipeline, estimator); });
  std::cout << "pipeline, EPE (mm): translation " << t << "; bump " << b << "\n";
  ExpectControlClearlyWorse(t, "translation, pipeline");
  ExpectControlClearlyWorse(b, "bump, pipeline");
}
