// The U-RAFT ITK filter: geometry, pipeline use and errors, with an untrained network.

#include "itkURAFTImageRegistrationFilter.h"

#include "uraftRegistrationMetrics.h"
#include "uraftSyntheticImages.h"

#include "itkWarpImageFilter.h"

#include <gtest/gtest.h>

#include <fstream>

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

/** Settings over the untrained network. */
URAFTSettings
UntrainedSettings()
{
  URAFTSettings settings;
  settings.modelFileName = UntrainedModelFile().string();
  return settings;
}

/** The untrained settings with this refinement. */
URAFTSettings
UntrainedSettings(FieldRefinement refinement)
{
  URAFTSettings settings = UntrainedSettings();
  settings.fieldRefinement.method = refinement;
  return settings;
}

/** A filter over the untrained network, for the pair, with these settings. */
FilterType::Pointer
UntrainedFilter(const ImageType * fixed, const ImageType * moving, const URAFTSettings & settings = UntrainedSettings())
{
  auto filter = FilterType::New();
  filter->SetFixedImage(fixed);
  filter->SetMovingImage(moving);
  filter->SetSettings(settings);
  return filter;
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
  filter->SetSettings(UntrainedSettings());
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
  EXPECT_NE(description.str().find("Iterations: 0 (the model's default)"), std::string::npos) << description.str();
}

TEST(URAFTImageRegistrationFilter, PrecisionReachesTheNetwork)
{
  synthetic::Grid grid;
  const auto fixed = synthetic::MakeSpeckleImage(grid);
  const auto moving = synthetic::MakeSpeckleImage(grid, 8);
  auto run = [&](InferencePrecision precision) {
    auto filter = FilterType::New();
    filter->SetFixedImage(fixed);
    filter->SetMovingImage(moving);
    EXPECT_EQ(filter->GetSettings().precision, InferencePrecision::Auto);
    auto settings = UntrainedSettings(FieldRefinement::None); // the network's own output
    settings.precision = precision;
    filter->SetSettings(settings);
    filter->Update();
    EXPECT_EQ(filter->GetFlowEstimator()->UsesBFloat16(), precision == InferencePrecision::BFloat16);
    std::ostringstream description;
    filter->Print(description);
    EXPECT_NE(description.str().find("Precision: " + ToString(precision)), std::string::npos);
    return DisplacementFieldToFlow(filter->GetOutput());
  };
  const auto single = run(InferencePrecision::Float32);
  const auto reduced = run(InferencePrecision::BFloat16);
  EXPECT_FALSE(torch::equal(single, reduced));
  EXPECT_LT((single - reduced).abs().mean().item<double>(), 0.02);
}

TEST(URAFTImageRegistrationFilter, RefinesTheNetworksFieldByDenseInverseSearchWhereAsked)
{
  synthetic::Grid grid;
  grid.degrees = 20.0;
  const auto moving = synthetic::MakeSpeckleImage(grid);
  const auto centre = synthetic::Centre(moving);
  const double c[2] = { centre[0], centre[1] };
  const double amplitude[2] = { 0.6, -0.45 }; // 2 and 1.5 pixels
  const auto truth = synthetic::MakeBumpField(moving, c, amplitude, 12.0);
  const auto fixed = synthetic::Warp(moving, truth);
  const MetricRegion interior{ nullptr, 8 };
  auto run = [&](FieldRefinement refinement) {
    auto filter = FilterType::New();
    filter->SetFixedImage(fixed);
    filter->SetMovingImage(moving);
    EXPECT_NE(filter->GetFieldRefiner(), nullptr); // automatic: dense inverse search or the fine update
    filter->SetSettings(UntrainedSettings(refinement));
    EXPECT_EQ(filter->GetFieldRefiner() == nullptr, refinement == FieldRefinement::None);
    filter->Update();
    std::ostringstream description;
    filter->Print(description);
    EXPECT_NE(description.str().find("FieldRefinement: " + ToString(refinement)), std::string::npos);
    const std::string refiner = refinement == FieldRefinement::None ? "none" : ToString(refinement);
    EXPECT_NE(description.str().find("FieldRefiner: " + refiner), std::string::npos) << description.str();
    return MeanEndPointError(filter->GetOutput(), truth, interior);
  };
  // The untrained network finds nothing; the refinement finds the bump from there.
  const double network = run(FieldRefinement::None);
  const double refined = run(FieldRefinement::DenseInverseSearch);
  EXPECT_LT(refined, 0.3 * network) << network << " -> " << refined << " mm";
}

TEST(URAFTImageRegistrationFilter, TheAutomaticRefinementIsTheFineUpdateWhereTheModelHasOneAndHalfResolutionFits)
{
  const auto pair = [](unsigned int rows) {
    synthetic::Grid grid;
    grid.ny = rows;
    const auto moving = synthetic::MakeSpeckleImage(grid);
    const auto centre = synthetic::Centre(moving);
    const double c[2] = { centre[0], centre[1] };
    const double amplitude[2] = { 0.4, -0.3 };
    return std::make_pair(synthetic::Warp(moving, synthetic::MakeBumpField(moving, c, amplitude, 12.0)), moving);
  };
  const auto withFineUpdate = TestFolder() / "untrained-fine-update.pt";
  {
    torch::manual_seed(2);
    Model model;
    model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
    model.metadata.iterations = 2;
    model.fineUpdate = FineUpdateBlock();
    model.metadata.fineUpdateIterations = 2;
    SaveModel(model, withFineUpdate);
  }
  auto run = [&](const std::filesystem::path & model, FieldRefinement refinement, unsigned int rows = 128) {
    auto settings = UntrainedSettings(refinement);
    settings.modelFileName = model.string();
    const auto [fixed, moving] = pair(rows);
    auto filter = UntrainedFilter(fixed, moving, settings);
    filter->Update();
    return DisplacementFieldType::Pointer(filter->GetOutput());
  };
  const auto difference = [](const DisplacementFieldType * a, const DisplacementFieldType * b) {
    return MeanEndPointError(a, b, MetricRegion{});
  };
  const auto automatic = run(withFineUpdate, FieldRefinement::Automatic);
  EXPECT_EQ(difference(automatic, run(withFineUpdate, FieldRefinement::None)), 0.0);
  EXPECT_GT(difference(automatic, run(withFineUpdate, FieldRefinement::DenseInverseSearch)), 1e-3);
  // 112 rows leave the network under 64 at half resolution: it sees them at full resolution, and DIS refines.
  EXPECT_EQ(difference(run(withFineUpdate, FieldRefinement::Automatic, 112),
                       run(withFineUpdate, FieldRefinement::DenseInverseSearch, 112)),
            0.0);
  const auto withoutFineUpdate = UntrainedModelFile();
  EXPECT_EQ(difference(run(withoutFineUpdate, FieldRefinement::Automatic),
                       run(withoutFineUpdate, FieldRefinement::DenseInverseSearch)),
            0.0);
}

TEST(URAFTImageRegistrationFilter, TheNetworkRunsAtHalfResolutionBeforeARefinementUnlessToldOtherwise)
{
  synthetic::Grid grid;
  grid.ny = 128; // the half resolution still leaves the network 64 pixels
  const auto fixed = synthetic::MakeSpeckleImage(grid);
  const auto moving = synthetic::MakeSpeckleImage(grid, 8);
  auto run = [&](FieldRefinement refinement, double scale) {
    auto settings = UntrainedSettings(refinement);
    EXPECT_EQ(settings.networkScale, URAFTSettings::AutomaticNetworkScale);
    settings.networkScale = scale;
    auto filter = UntrainedFilter(fixed, moving, settings);
    filter->Update();
    std::ostringstream description;
    filter->Print(description);
    EXPECT_NE(description.str().find(scale == 0.0 ? " (automatic)" : "NetworkScale: 0.75\n"), std::string::npos)
      << description.str();
    return filter->GetFlowEstimator()->GetNetworkScale();
  };
  EXPECT_EQ(run(FieldRefinement::DenseInverseSearch, 0.0), 0.5);
  EXPECT_EQ(run(FieldRefinement::None, 0.0), 1.0);
  EXPECT_EQ(run(FieldRefinement::None, 0.75), 0.75);
  {
    // Frames whose half would leave the network fewer pixels are registered at full resolution.
    synthetic::Grid small = grid;
    small.ny = 2 * URAFTSettings::HalfResolutionMinimumSide - 2;
    auto filter = UntrainedFilter(synthetic::MakeSpeckleImage(small), synthetic::MakeSpeckleImage(small, 8));
    filter->Update();
    EXPECT_EQ(filter->GetFlowEstimator()->GetNetworkScale(), 1.0);
  }

  auto tooLarge = UntrainedSettings();
  tooLarge.networkScale = 5.0;
  EXPECT_THROW(UntrainedFilter(fixed, moving, tooLarge)->Update(), itk::ExceptionObject);

  // A refiner set as an object after the settings decides the automatic scale as well.
  auto filter = UntrainedFilter(fixed, moving);
  filter->SetFieldRefiner(nullptr);
  filter->Update();
  EXPECT_EQ(filter->GetFlowEstimator()->GetNetworkScale(), 1.0);
}

TEST(URAFTImageRegistrationFilter, TheNetworkAloneMakesTwoResidualPassesUnlessToldOtherwise)
{
  synthetic::Grid grid;
  const auto fixed = synthetic::MakeSpeckleImage(grid);
  const auto moving = synthetic::MakeSpeckleImage(grid, 8);
  auto run = [&](FieldRefinement refinement, int passes) {
    auto settings = UntrainedSettings(refinement);
    EXPECT_EQ(settings.residualPasses, URAFTSettings::AutomaticResidualPasses);
    settings.residualPasses = passes;
    auto filter = UntrainedFilter(fixed, moving, settings);
    filter->Update();
    std::ostringstream description;
    filter->Print(description);
    EXPECT_NE(description.str().find(passes < 0 ? " (automatic)" : "ResidualPasses: 1\n"), std::string::npos)
      << description.str();
    return filter->GetFlowEstimator()->GetResidualPasses();
  };
  EXPECT_EQ(run(FieldRefinement::DenseInverseSearch, -1), 0);
  EXPECT_EQ(run(FieldRefinement::None, -1), 2);
  EXPECT_EQ(run(FieldRefinement::DenseInverseSearch, 1), 1);

  auto negative = UntrainedSettings();
  negative.residualPasses = -2;
  EXPECT_THROW(UntrainedFilter(fixed, moving, negative)->Update(), itk::ExceptionObject);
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
  filter->SetSettings(UntrainedSettings());
  filter->Update();
  EXPECT_TRUE(SameGrid(filter->GetOutput(), fixed));

  // The values: a known translation in mm survives the moving image's other grid (finer, shifted).
  const double anywhere[2] = { 0.0, 0.0 };
  const double shift[2] = { 0.6, -0.4 };
  const auto onFixedGrid = synthetic::MakeSpeckleImage(grid, 5);
  const auto translation = synthetic::MakeBumpField(onFixedGrid, anywhere, shift, 1e9);
  synthetic::Grid finer = grid;
  finer.nx = 2 * grid.nx;
  finer.ny = 2 * grid.ny;
  finer.spacing[0] = 0.5 * grid.spacing[0];
  finer.spacing[1] = 0.5 * grid.spacing[1];
  finer.origin[0] = grid.origin[0] - 1.1;
  auto translated = UntrainedFilter(synthetic::Warp(onFixedGrid, translation),
                                    ResampleOntoGrid(onFixedGrid, synthetic::MakeSpeckleImage(finer)));
  translated->Update();
  MetricRegion interior;
  interior.borderMargin = 12;
  const auto error = EndPointError(translated->GetOutput(), translation, interior).mean;
  EXPECT_LT(error, 0.1 * std::hypot(shift[0], shift[1])) << error << " mm";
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
  URAFTSettings foreignSettings;
  foreignSettings.modelFileName = text.string();
  foreign->SetSettings(foreignSettings);
  expectError(foreign, "not a U-RAFT model file");

  if (!torch::cuda::is_available())
  {
    auto cuda = FilterType::New();
    cuda->SetFixedImage(image);
    cuda->SetMovingImage(image);
    auto onCUDA = UntrainedSettings();
    onCUDA.device = "cuda";
    cuda->SetSettings(onCUDA);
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
  small->SetSettings(UntrainedSettings());
  expectError(small, "at least 16x16");
}
