#include "uraftURAFTSettings.h"

#include "uraftFlowEstimator.h"
#include "uraftRAFT.h"

#include <gtest/gtest.h>

#include <limits>
#include <sstream>

using namespace uraft;

TEST(URAFTSettings, ResolveChoosesTheNetworksScaleAndPassesForTheRefinement)
{
  URAFTSettings refined;
  EXPECT_EQ(refined.networkScale, URAFTSettings::AutomaticNetworkScale);
  EXPECT_EQ(refined.residualPasses, URAFTSettings::AutomaticResidualPasses);
  EXPECT_EQ(refined.Resolve().networkScale, 0.5); // the refinement restores the detail
  EXPECT_EQ(refined.Resolve().residualPasses, 0);
  // Not below the side the network's correlation pyramid needs.
  EXPECT_EQ(refined.Resolve(true, 2 * URAFTSettings::HalfResolutionMinimumSide).networkScale, 0.5);
  EXPECT_EQ(refined.Resolve(true, 2 * URAFTSettings::HalfResolutionMinimumSide - 1).networkScale, 1.0);
  EXPECT_EQ(refined.Resolve(true, 48).networkScale, 1.0);

  URAFTSettings alone;
  alone.fieldRefinement.method = FieldRefinement::None;
  EXPECT_EQ(alone.Resolve().networkScale, 1.0);
  EXPECT_EQ(alone.Resolve().residualPasses, 2);

  // A concrete choice is kept, and resolving twice changes nothing.
  alone.networkScale = 0.75;
  alone.residualPasses = 1;
  EXPECT_EQ(alone.Resolve().networkScale, 0.75);
  EXPECT_EQ(alone.Resolve().residualPasses, 1);
  EXPECT_EQ(alone.Resolve().Resolve().networkScale, 0.75);
}

TEST(URAFTSettings, ResolveRefusesValuesOutOfRange)
{
  for (const double scale : { -0.5, 4.5, std::numeric_limits<double>::quiet_NaN() })
  {
    URAFTSettings settings;
    settings.networkScale = scale;
    EXPECT_THROW(settings.Resolve(), std::invalid_argument) << scale;
  }
  URAFTSettings settings;
  settings.residualPasses = -2;
  EXPECT_THROW(settings.Resolve(), std::invalid_argument);
  settings = {};
  settings.memoryBudget = 0.0;
  EXPECT_THROW(settings.Resolve(), std::invalid_argument);
}

TEST(URAFTSettings, WarmStartedRegistrationsUseTheirOwnIterations)
{
  URAFTSettings settings;
  EXPECT_EQ(settings.IterationsFor(false), 0u); // the model's default
  EXPECT_EQ(settings.IterationsFor(true), 1u);
  settings.iterations = 6; // a request holds for every registration
  EXPECT_EQ(settings.IterationsFor(true), 6u);
}

TEST(URAFTSettings, ApplyToGivesTheEstimatorTheResolvedSettings)
{
  torch::manual_seed(1);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  FlowEstimator estimator(model);
  URAFTSettings settings;
  settings.fieldRefinement.method = FieldRefinement::None;
  settings.zeroMotionCalibration = false;
  settings.precision = InferencePrecision::Float32;
  settings.ApplyTo(estimator, /*warmStarted=*/true);
  EXPECT_EQ(estimator.GetNetworkScale(), 1.0);
  EXPECT_EQ(estimator.GetResidualPasses(), 2);
  EXPECT_FALSE(estimator.GetZeroMotionCalibration());
  EXPECT_EQ(estimator.GetPrecision(), InferencePrecision::Float32);
}

TEST(URAFTSettings, AFineUpdateIsResolvedAsARefinementWhereNoneFollows)
{
  torch::manual_seed(1);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  model.fineUpdate = FineUpdateBlock();
  model.metadata.fineUpdateIterations = 2;
  FlowEstimator estimator(model);
  URAFTSettings settings;
  settings.fieldRefinement.method = FieldRefinement::None;
  settings.ApplyTo(estimator, false, /*refined=*/false, 256);
  EXPECT_EQ(estimator.GetNetworkScale(), 0.5);
  EXPECT_EQ(estimator.GetResidualPasses(), 0);
  EXPECT_EQ(estimator.FineUpdateIterations(), 2);
  // Small frames keep the network at full resolution; a refinement replaces the fine update.
  settings.ApplyTo(estimator, false, false, 100);
  EXPECT_EQ(estimator.GetNetworkScale(), 1.0);
  settings.ApplyTo(estimator, false, /*refined=*/true, 256);
  EXPECT_EQ(estimator.FineUpdateIterations(), 0);
  EXPECT_EQ(estimator.GetNetworkScale(), 0.5);
  // What is set explicitly stays.
  settings.networkScale = 1.0;
  settings.residualPasses = 1;
  settings.ApplyTo(estimator, false, false, 256);
  EXPECT_EQ(estimator.GetNetworkScale(), 1.0);
  EXPECT_EQ(estimator.GetResidualPasses(), 1);
  EXPECT_EQ(estimator.FineUpdateIterations(), 2);
  // Without the fine update, the network alone as it is without one.
  URAFTSettings without;
  without.fieldRefinement.method = FieldRefinement::None;
  without.fineUpdate = false;
  without.ApplyTo(estimator, false, false, 256);
  EXPECT_EQ(estimator.FineUpdateIterations(), 0);
  EXPECT_EQ(estimator.GetNetworkScale(), 1.0);
  EXPECT_EQ(estimator.GetResidualPasses(), 2);
}

TEST(URAFTSettings, AnAutomaticRefinementGivesWayToTheFineUpdate)
{
  torch::manual_seed(1);
  Model model;
  model.network = RAFT(RAFTConfiguration::For(RAFTVariant::Small));
  FlowEstimator without(model);
  model.fineUpdate = FineUpdateBlock();
  model.metadata.fineUpdateIterations = 2;
  FlowEstimator with(model);
  URAFTSettings settings;
  EXPECT_EQ(settings.fieldRefinement.method, FieldRefinement::Automatic);
  EXPECT_FALSE(settings.Refines(with));
  EXPECT_FALSE(settings.Refines(with, 2 * URAFTSettings::HalfResolutionMinimumSide));
  EXPECT_TRUE(settings.Refines(with, 2 * URAFTSettings::HalfResolutionMinimumSide - 1)); // seen at full resolution
  EXPECT_TRUE(settings.Refines(without));
  settings.ApplyTo(with);
  EXPECT_EQ(with.FineUpdateIterations(), 2);
  EXPECT_EQ(with.GetNetworkScale(), 0.5);
  EXPECT_EQ(with.GetResidualPasses(), 0);
  settings.fineUpdate = false;
  EXPECT_TRUE(settings.Refines(with));
  settings.ApplyTo(with);
  EXPECT_EQ(with.FineUpdateIterations(), 0);
  settings.fineUpdate = true;
  settings.fieldRefinement.method = FieldRefinement::DenseInverseSearch;
  EXPECT_TRUE(settings.Refines(with));
  settings.fieldRefinement.method = FieldRefinement::None;
  EXPECT_FALSE(settings.Refines(with));
  EXPECT_FALSE(settings.Refines(without));
}

TEST(URAFTSettings, PrintSaysWhatAutomaticResolvesTo)
{
  std::ostringstream text;
  URAFTSettings{}.Print(text, "  ");
  EXPECT_NE(text.str().find("  NetworkScale: 0.5 (automatic; 1 where the shorter side is under 128 pixels)\n"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("  ResidualPasses: 0 (automatic)\n"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("ModelFileName: (shipped model)"), std::string::npos) << text.str();
}
