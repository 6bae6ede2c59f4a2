// The U-RAFT ITK filter: geometry, pipeline use and errors with an untrained network, accuracy with the
// shipped model.

#include "itkURAFTImageRegistrationFilter.h"

#include "uraftDemonsRegistration.h"
#include "uraftRegistrationMetrics.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSyntheticImages.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkWarpImageFilter.h"

#include <gtest/gtest.h>

namespace
{

using namespace uraft;
using FilterType = itk::URAFTImageRegistrationFilter<ImageType, ImageType, DisplacementFieldType>;

std::filesystem::path
TestFolder()
{
  auto folder = std::filesystem::temp_directory_path() / ("uraft-filter-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  return folder;
}

/** An untrained small network: enough to check geometry and plumbing. */
std::filesystem::path
UntrainedModelFile()
{
  const auto path = TestFolder() / "untrained.pt";
  if (!std::filesystem::exists(path))
  {
    torch::manual_seed(1);
    Model model;
    model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
    model.metadata.iterations = 2;
    SaveModel(model, path);
  }
  return path;
}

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
Register(const ImageType * fixed, const ImageType * moving, const std::shared_ptr<FlowEstimator> & estimator)
{
  auto filter = FilterType::New();
  filter->SetFixedImage(fixed);
  filter->SetMovingImage(moving);
  filter->SetFlowEstimator(estimator);
  filter->SetNumberOfThreads(2);
  filter->Update();
  return filter->GetOutput();
}

} // namespace

TEST(URAFTImageRegistrationFilter, OutputLiesOnTheFixedGridAndFeedsWarpImageFilter)
{
  synthetic::Grid grid;
  grid.degrees = 15.0;
  grid.spacing[1] = 0.45;
  const auto fixed = synthetic::MakeSpeckleImage(grid);
  const auto moving = synthetic::MakeSpeckleImage(grid, 8);

  auto filter = FilterType::New();
  filter->SetFixedImage(fixed);
  filter->SetMovingImage(moving);
  filter->SetModelFileName(UntrainedModelFile().string());
  int progressEvents = 0;
  auto observer = itk::CStyleCommand::New();
  observer->SetClientData(&progressEvents);
  observer->SetCallback([](itk::Object *, const itk::EventObject &, void * count) { ++*static_cast<int *>(count); });
  filter->AddObserver(itk::ProgressEvent(), observer);

  // Mid-pipeline: the warp pulls the registration.
  auto warp = itk::WarpImageFilter<ImageType, ImageType, DisplacementFieldType>::New();
  warp->SetInput(moving);
  warp->SetDisplacementField(filter->GetOutput());
  warp->SetOutputParametersFromImage(fixed);
  warp->Update();

  const auto * field = filter->GetDisplacementField();
  EXPECT_TRUE(SameGrid(field, fixed));
  EXPECT_EQ(warp->GetOutput()->GetLargestPossibleRegion(), fixed->GetLargestPossibleRegion());
  EXPECT_GE(progressEvents, 3);
  EXPECT_EQ(filter->GetIterationsRun(), 2u);
  std::ostringstream description;
  filter->Print(description);
  EXPECT_NE(description.str().find("NumberOfIterations"), std::string::npos);
}

TEST(URAFTImageRegistrationFilter, ConvertsPixelsToMillimetresWithDirection)
{
  synthetic::Grid grid;
  grid.degrees = 30.0;
  grid.spacing[0] = 0.2;
  grid.spacing[1] = 0.5;
  const auto image = synthetic::MakeSpeckleImage(grid);
  // Flow of (1, 2) pixels must become D S (1, 2) mm.
  auto flow = torch::zeros({ 2, static_cast<int64_t>(grid.ny), static_cast<int64_t>(grid.nx) });
  flow[0].fill_(1.0);
  flow[1].fill_(2.0);
  const auto field = FlowToDisplacementField(flow, image);
  const auto u = field->GetPixel({ { 3, 4 } });
  const auto & d = image->GetDirection();
  EXPECT_NEAR(u[0], d[0][0] * 0.2 + d[0][1] * 1.0, 1e-5);
  EXPECT_NEAR(u[1], d[1][0] * 0.2 + d[1][1] * 1.0, 1e-5);
  EXPECT_TRUE(torch::allclose(DisplacementFieldToFlow(field), flow, 1e-4, 1e-4));
}

TEST(URAFTImageRegistrationFilter, ResamplesAMovingImageOnAnotherGrid)
{
  synthetic::Grid grid;
  const auto fixed = synthetic::MakeSpeckleImage(grid);
  synthetic::Grid other = grid;
  other.nx = 90;
  other.spacing[0] = 0.41;
  other.origin[0] = -15.0;
  const auto moving = synthetic::MakeSpeckleImage(other);
  auto filter = FilterType::New();
  filter->SetFixedImage(fixed);
  filter->SetMovingImage(moving);
  filter->SetModelFileName(UntrainedModelFile().string());
  filter->Update();
  EXPECT_TRUE(SameGrid(filter->GetOutput(), fixed));
}

TEST(URAFTImageRegistrationFilter, ErrorsAreClearExceptions)
{
  synthetic::Grid grid;
  const auto image = synthetic::MakeSpeckleImage(grid);
  auto expectError = [&](FilterType * filter, const std::string & fragment) {
    try
    {
      filter->Update();
      FAIL() << "no exception";
    }
    catch (const itk::ExceptionObject & error)
    {
      EXPECT_NE(std::string(error.GetDescription()).find(fragment), std::string::npos) << error.GetDescription();
    }
  };
  auto foreign = FilterType::New();
  foreign->SetFixedImage(image);
  foreign->SetMovingImage(image);
  const auto text = TestFolder() / "foreign.pt";
  std::ofstream(text) << "not a model";
  foreign->SetModelFileName(text.string());
  expectError(foreign, "not a U-RAFT model file");

  if (!torch::cuda::is_available())
  {
    auto cuda = FilterType::New();
    cuda->SetFixedImage(image);
    cuda->SetMovingImage(image);
    cuda->SetModelFileName(UntrainedModelFile().string());
    cuda->SetDevice("cuda");
    expectError(cuda, "CUDA is unavailable");
  }

  synthetic::Grid tinyGrid;
  tinyGrid.nx = 12;
  tinyGrid.ny = 40;
  const auto tiny = synthetic::Allocate<ImageType>(tinyGrid);
  tiny->FillBuffer(1.0f);
  auto small = FilterType::New();
  small->SetFixedImage(tiny);
  small->SetMovingImage(tiny);
  small->SetModelFileName(UntrainedModelFile().string());
  expectError(small, "at least 16x16");
}

TEST(URAFTImageRegistrationFilter, IdentityPairGivesANearZeroField)
{
  REQUIRE_SHIPPED_MODEL();
  synthetic::Grid grid;
  const auto image = synthetic::MakeSpeckleImage(grid);
  const auto field = Register(image, image, ShippedModel());
  EXPECT_LT(MeanDisplacementMagnitude(field), 0.3 * grid.spacing[0]);
}

TEST(URAFTImageRegistrationFilter, RecoversATranslationAndASmoothDeformation)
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
  const auto translationError = EndPointError(Register(translated, moving, ShippedModel()), translation, region);
  EXPECT_LT(translationError.mean, 0.25 * std::hypot(shift[0], shift[1]));

  const auto centre = synthetic::Centre(moving);
  const double c[2] = { centre[0], centre[1] };
  const double amplitude[2] = { 1.2, 1.8 };
  const auto bump = synthetic::MakeBumpField(moving, c, amplitude, 6.0);
  const auto deformed = synthetic::Warp(moving, bump);
  const auto identity = EndPointError(synthetic::MakeBumpField(moving, c, anywhere, 6.0), bump, region).mean;
  const auto error = EndPointError(Register(deformed, moving, ShippedModel()), bump, region).mean;
  EXPECT_LT(error, 0.4 * identity) << "identity EPE " << identity;
}

TEST(URAFTImageRegistrationFilter, BeatsDiffeomorphicDemonsOnSimulatedUltrasound)
{
  REQUIRE_SHIPPED_MODEL();
  double uraftError = 0.0, demonsError = 0.0;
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
    // The frame farthest from the reference breathing state.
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
    uraftError += EndPointError(Register(fixed, moving, ShippedModel()), truth, region).mean;
    demonsError += EndPointError(RegisterWithDemons(fixed, moving), truth, region).mean;
  }
  EXPECT_LT(uraftError, demonsError) << "U-RAFT " << uraftError / 3 << " mm, demons " << demonsError / 3 << " mm";
}
