#include "uraftMotionCompensation.h"

#include "uraftImageIO.h"
#include "uraftImageSimilarity.h"
#include "uraftModelFile.h"
#include "uraftFlowEstimator.h"
#include "uraftRAFT.h"
#include "uraftRegistrationMetrics.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSequenceFrameWriter.h"
#include "uraftSequenceIO.h"

#include "itkMacro.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace
{

using namespace uraft;

/** A small breathing sequence: 64 x 64 pixels of 0.45 mm, 15 s at 4 frames per second (about 3.4 breaths at a
 *  non-integer rate), out-of-plane decorrelation growing with the depth of breath, frame 0 at end-exhalation.
 *  The breaths vary by 2 % in period and depth: with so few breaths, larger variability makes the simulator's
 *  mean rate (breaths elapsed over the duration) differ from any spectral estimate by more than the tolerance. */
RespiratorySimulationParameters Breathing(Tissue tissue, unsigned frames = 60)
{
  RespiratorySimulationParameters p;
  p.width = 64;
  p.height = 64;
  p.spacing = 0.45;
  p.origin[0] = -14.4;
  p.origin[1] = 2.0;
  p.tissue = tissue;
  p.numberOfFrames = frames;
  p.frameRate = 4.0;
  p.respirationRate = 13.7;
  p.amplitude = 3.0;
  p.cycleVariability = 0.02;
  p.outOfPlane = 0.15;
  p.startPhase = 0.0;
  p.seed = tissue == Tissue::Lung ? 11 : 23;
  return p;
}

MetricRegion Inner()
{
  MetricRegion region;
  region.borderMargin = 8;
  return region;
}

/** Mean over the frames but the first of the mean ||u_est - u_true|| and of the mean ||u_true||. */
std::pair<double, double> ResidualAgainstTruth(const DisplacementFieldSequence & estimated,
                                               const DisplacementFieldSequence & truth)
{
  double residual = 0.0;
  double motion = 0.0;
  for (std::size_t i = 1; i < truth.fields.size(); ++i)
  {
    residual += ResidualMotion(truth.fields[i], estimated.fields[i], Inner());
    motion += MeanDisplacementMagnitude(truth.fields[i], Inner());
  }
  const double frames = static_cast<double>(truth.fields.size() - 1);
  return { residual / frames, motion / frames };
}

/** Mean NCC of frames 1.. with frame `reference`. */
double MeanNCC(const ImageSequence & sequence, const ImageType * reference)
{
  double sum = 0.0;
  for (std::size_t i = 1; i < sequence.frames.size(); ++i)
  {
    sum += NormalizedCrossCorrelation(reference, sequence.frames[i], Inner());
  }
  return sum / static_cast<double>(sequence.frames.size() - 1);
}

/** Empty when a model exists, else why not. */
std::string MissingModel()
{
  try
  {
    const auto path = DefaultModelPath();
    if (!std::filesystem::is_regular_file(path))
    {
      return "model file " + path.string() + " does not exist";
    }
    return {};
  }
  catch (const std::exception & error)
  {
    return error.what();
  }
}

/** The shipped model's architecture and inference settings with freshly initialised weights: the control that a
 *  model-quality figure must clearly beat to measure the model. */
std::shared_ptr<FlowEstimator> UntrainedModel()
{
  torch::manual_seed(0);
  return std::make_shared<FlowEstimator>(UntrainedCopy(LoadModel(DefaultModelPath())));
}

/** Compensates the tissue's breathing sequence and checks it against the truth; returns the share of the true motion
 *  removed. `uraft` and `estimator` (null: the settings' model) apply to the uraft method. */
double CheckAccuracy(Tissue tissue, const std::string & method, const URAFTSettings & uraft = {},
                     std::shared_ptr<FlowEstimator> estimator = {})
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(tissue));
  CompensationParameters parameters;
  parameters.method = method;
  parameters.registration.uraft = uraft;
  parameters.registration.flowEstimator = std::move(estimator);
  parameters.region = Inner();
  parameters.computeResidual = false; // measured against the ground truth instead (and in the tests below)
  const CompensationResult result = CompensateRespiratoryMotion(simulation.sequence, parameters);

  const auto [residual, motion] = ResidualAgainstTruth(result.fields, simulation.groundTruth);
  const double ncc = MeanNCC(simulation.sequence, simulation.sequence.frames[0]);
  const double nccCompensated = MeanNCC(result.compensated, simulation.sequence.frames[0]);
  std::cout << ToString(tissue) << " / " << method << ": true motion " << motion
            << " mm, residual against truth " << residual << " mm (" << 100.0 * (1.0 - residual / motion)
            << " % less); mean displacement found " << result.reduction.before << " mm; NCC to the reference " << ncc
            << " -> " << nccCompensated << "; rate " << result.respirationRate << " vs true "
            << simulation.respirationRate << " breaths/min" << std::endl;

  EXPECT_LT(residual, 0.4 * motion);
  EXPECT_NEAR(result.respirationRate, simulation.respirationRate, 0.5);
  EXPECT_NEAR(result.dominantFrequency * 60.0, result.respirationRate, 1e-9);
  EXPECT_GT(nccCompensated, ncc);
  EXPECT_NEAR(result.reduction.before, motion, 0.35 * motion);
  return 1.0 - residual / motion;
}

URAFTSettings NetworkAlone()
{
  URAFTSettings settings;
  settings.fieldRefinement.method = FieldRefinement::None;
  return settings;
}

TEST(MotionCompensation, AnUnknownMethodIsRefusedBeforeAnyRegistration)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Lung, 4));
  CompensationParameters parameters;
  parameters.method = "bspline";
  EXPECT_THROW(CompensateRespiratoryMotion(simulation.sequence, parameters), std::invalid_argument);
}

TEST(MotionCompensation, DiffeomorphicDemonsLungCutsResidualMotionAndFindsTheRate)
{
  CheckAccuracy(Tissue::Lung, "diffeomorphicDemons");
}

TEST(MotionCompensation, DiffeomorphicDemonsLiverCutsResidualMotionAndFindsTheRate)
{
  CheckAccuracy(Tissue::Liver, "diffeomorphicDemons");
}

TEST(MotionCompensation, ModelQualityURAFTLungCutsResidualMotionAndFindsTheRate)
{
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  EXPECT_GT(CheckAccuracy(Tissue::Lung, "uraft"), 0.82); // today's 85.0 % (Docs/Results.md)
}

TEST(MotionCompensation, ModelQualityURAFTLiverCutsResidualMotionAndFindsTheRate)
{
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  EXPECT_GT(CheckAccuracy(Tissue::Liver, "uraft"), 0.88); // today's 90.2 %
}

TEST(MotionCompensation, ModelQualityURAFTNetworkAloneBeatsItsUntrainedControl)
{
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  const double shipped = CheckAccuracy(Tissue::Lung, "uraft", NetworkAlone());
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Lung));
  CompensationParameters parameters;
  parameters.registration.uraft = NetworkAlone();
  parameters.registration.flowEstimator = UntrainedModel();
  parameters.computeResidual = false;
  parameters.region = Inner();
  const auto [residual, motion] = ResidualAgainstTruth(RegisterSequence(simulation.sequence, parameters),
                                                       simulation.groundTruth);
  const double untrained = 1.0 - residual / motion;
  std::cout << "lung, network alone: " << 100.0 * shipped << " % of the true motion removed, untrained "
            << 100.0 * untrained << " %" << std::endl;
  EXPECT_GT(shipped, 0.8); // today's 86.5 %
  EXPECT_GT(shipped, untrained + 0.3) << "the untrained network does nearly as well";
}

TEST(URAFTNetworkAcceptance, CompensationOwesItsAccuracyToTheNetwork)
{
  // The default pipeline over an untrained network must do clearly worse than over the shipped one; not yet true
  // (the refinement does most of the work), so this runs only in the model-quality preset.
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  for (const Tissue tissue : { Tissue::Lung, Tissue::Liver })
  {
    const double shipped = CheckAccuracy(tissue, "uraft");
    const double untrained = CheckAccuracy(tissue, "uraft", {}, UntrainedModel());
    EXPECT_GT(1.0 - untrained, 1.25 * (1.0 - shipped))
      << ToString(tissue) << ": " << 100.0 * shipped << " % of the motion removed, untrained " << 100.0 * untrained
      << " %: the untrained network does as well";
  }
}

TEST(MotionCompensation, ModelQualityURAFTLeavesLessResidualMotionThanDemons)
{
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Lung, 24));
  CompensationParameters parameters;
  parameters.computeResidual = false;
  parameters.method = "uraft";
  const auto uraft = ResidualAgainstTruth(RegisterSequence(simulation.sequence, parameters), simulation.groundTruth);
  parameters.method = "diffeomorphicDemons";
  const auto demons = ResidualAgainstTruth(RegisterSequence(simulation.sequence, parameters), simulation.groundTruth);
  std::cout << "residual against truth: uraft " << uraft.first << " mm, diffeomorphic demons " << demons.first
            << " mm (true motion " << uraft.second << " mm)" << std::endl;
  EXPECT_LT(uraft.first, 0.08); // today's 0.068 mm (demons 0.105 mm); its control, the pipeline over an untrained
                                // network, is URAFTNetworkAcceptance.CompensationOwesItsAccuracyToTheNetwork
  EXPECT_LT(uraft.first, 0.8 * demons.first);
}

TEST(MotionCompensation, FramesRegisteredInParallelRunsMatchOneAtATime)
{
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 24));
  CompensationParameters parameters;
  parameters.method = "uraft";
  parameters.referenceFrame = 4; // runs in both directions from the reference
  parameters.parallelFrames = 1;
  const auto oneAtATime = RegisterSequence(simulation.sequence, parameters);
  parameters.parallelFrames = 3;
  std::vector<std::size_t> progress;
  const auto inRuns = RegisterSequence(simulation.sequence, parameters,
                                       [&](std::size_t done, std::size_t total) {
                                         EXPECT_EQ(total, 23u);
                                         progress.push_back(done);
                                       });

  ASSERT_EQ(inRuns.fields.size(), 24u);
  EXPECT_EQ(inRuns.timestamps, simulation.sequence.timestamps);
  EXPECT_EQ(MeanDisplacementMagnitude(inRuns.fields[4]), 0.0);
  // Each frame is found as one at a time finds it: exactly in the first run, and within a few micrometres from the
  // first frame of another run on (which starts from zero instead of its neighbour's field).
  for (std::size_t i = 0; i < 24; ++i)
  {
    ASSERT_TRUE(SameGrid(inRuns.fields[i], simulation.sequence.frames[4]));
    EXPECT_LT(ResidualMotion(oneAtATime.fields[i], inRuns.fields[i], Inner()), 0.02) << "frame " << i;
  }
  const double motion = ResidualAgainstTruth(oneAtATime, simulation.groundTruth).second;
  EXPECT_NEAR(ResidualAgainstTruth(inRuns, simulation.groundTruth).first,
              ResidualAgainstTruth(oneAtATime, simulation.groundTruth).first, 0.01 * motion);
  // One report per frame, one at a time, counting up.
  ASSERT_EQ(progress.size(), 23u);
  for (std::size_t k = 0; k < progress.size(); ++k)
  {
    EXPECT_EQ(progress[k], k + 1);
  }
}

TEST(MotionCompensation, AFailureInAParallelRunReachesTheCaller)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 6));
  CompensationParameters parameters;
  parameters.method = "demons";
  parameters.parallelFrames = 2;
  parameters.registration.demons.iterations.assign(17, 10); // more pyramid levels than a 64-pixel frame has
  EXPECT_THROW(RegisterSequence(simulation.sequence, parameters), std::invalid_argument);
  parameters.registration.demons.iterations.assign(2, 10);
  const auto fields = RegisterSequence(simulation.sequence, parameters);
  EXPECT_EQ(fields.fields.size(), 6u);
}

TEST(MotionCompensation, StreamedFromAFileItMeasuresWhatItMeasuresInMemory)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 20));
  const auto folder = std::filesystem::temp_directory_path() / ("uraftStreamedCompensation_" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  WriteSequence(simulation.sequence, folder / "liver.igs.mha", /*asUInt8=*/true, /*compress=*/false);
  const FileFrameSource source(folder / "liver.igs.mha");
  ASSERT_TRUE(source.Streams());
  const ImageSequence sequence = ReadSequence(folder / "liver.igs.mha");

  CompensationParameters parameters;
  parameters.method = "demons";
  parameters.parallelFrames = 2;
  parameters.referenceFrame = 7;
  parameters.region = Inner();
  const CompensationResult inMemory = CompensateRespiratoryMotion(sequence, parameters);

  std::multiset<std::size_t> handed;
  {
    SequenceFrameWriter fields(folder / "fields.mha", sequence.frames[0], sequence.timestamps,
                               SequenceFrameWriter::Pixel::Displacement);
    const CompensationMeasures streamed =
      CompensateRespiratoryMotion(source, parameters, [&](const CompensatedFrame & frame) {
        handed.insert(frame.index);
        ASSERT_TRUE(frame.field && frame.compensated && frame.residualField && frame.original);
        fields.WriteField(frame.index, frame.field);
      });
    fields.Commit();
    EXPECT_EQ(streamed.meanDisplacementBefore, inMemory.meanDisplacementBefore);
    EXPECT_EQ(streamed.meanDisplacementAfter, inMemory.meanDisplacementAfter);
    EXPECT_EQ(streamed.respiratorySignal, inMemory.respiratorySignal);
    EXPECT_EQ(streamed.respirationRate, inMemory.respirationRate);
    EXPECT_EQ(streamed.largestMotion.index, inMemory.largestMotion.index);
  }
  EXPECT_EQ(handed.size(), 20u);
  EXPECT_EQ(std::set<std::size_t>(handed.begin(), handed.end()).size(), 20u) << "a frame was handed on twice";
  const DisplacementFieldSequence written = ReadDisplacementFieldSequence(folder / "fields.mha");
  ASSERT_EQ(written.fields.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i)
  {
    EXPECT_EQ(ResidualMotion(written.fields[i], inMemory.fields.fields[i]), 0.0) << "field " << i;
  }
  std::filesystem::remove_all(folder);
}

/** A sequence whose frame `failing` cannot be read. */
class FailingFrameSource : public InMemoryFrameSource
{
public:
  FailingFrameSource(const ImageSequence & sequence, std::size_t failing)
    : InMemoryFrameSource(sequence)
    , m_Failing(failing)
  {}
  ImageType::ConstPointer Frame(std::size_t index) const override
  {
    if (index == m_Failing)
    {
      throw std::runtime_error("frame " + std::to_string(index) + " is unreadable");
    }
    return InMemoryFrameSource::Frame(index);
  }

private:
  std::size_t m_Failing;
};

TEST(MotionCompensation, AFailureMidStreamReachesTheCallerAndTheOutputsLeaveNothing)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 12));
  const auto folder = std::filesystem::temp_directory_path() / ("uraftFailedStream_" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  CompensationParameters parameters;
  parameters.method = "demons";
  parameters.parallelFrames = 2;
  std::size_t handed = 0;
  try
  {
    SequenceFrameWriter compensated(folder / "compensated.igs.mha", simulation.sequence.frames[0],
                                    simulation.sequence.timestamps);
    CompensateRespiratoryMotion(FailingFrameSource(simulation.sequence, 9), parameters,
                                [&](const CompensatedFrame & frame) {
                                  compensated.WriteFrame(frame.index, frame.compensated);
                                  ++handed;
                                });
    compensated.Commit();
    FAIL() << "the unreadable frame went unnoticed";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_STREQ(error.what(), "frame 9 is unreadable");
  }
  EXPECT_GT(handed, 1u) << "the failure came before any frame was handed on";
  EXPECT_TRUE(std::filesystem::is_empty(folder)) << "a half-written output was left behind";
  std::filesystem::remove_all(folder);
}

TEST(MotionCompensation, URAFTWithAMissingModelFailsClearly)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 4));
  CompensationParameters parameters;
  parameters.method = "uraft";
  parameters.registration.uraft.modelFileName = "/nonexistent/uraft-small.pt";
  try
  {
    CompensateRespiratoryMotion(simulation.sequence, parameters);
    FAIL() << "expected an exception";
  }
  catch (const std::exception & error)
  {
    EXPECT_NE(std::string(error.what()).find("uraft-small.pt"), std::string::npos) << error.what();
  }
}

TEST(MotionCompensation, OtherReferenceFrameWarmStartAndProgress)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 24));
  CompensationParameters parameters;
  parameters.method = "diffeomorphicDemons";
  parameters.referenceFrame = 12;
  parameters.region = Inner();
  std::vector<CompensationProgress> progress;
  const CompensationResult result = CompensateRespiratoryMotion(
    simulation.sequence, parameters, [&](const CompensationProgress & p) { progress.push_back(p); });

  ASSERT_EQ(result.fields.fields.size(), 24u);
  EXPECT_EQ(MeanDisplacementMagnitude(result.fields.fields[12]), 0.0);
  EXPECT_EQ(result.meanDisplacementBefore[12], 0.0);
  EXPECT_TRUE(SameGrid(result.fields.fields[3], simulation.sequence.frames[12]));
  EXPECT_EQ(result.compensated.timestamps, simulation.sequence.timestamps);
  EXPECT_TRUE(SameGrid(result.compensated.frames[5], simulation.sequence.frames[12]));
  const ImageType * reference = simulation.sequence.frames[12];
  EXPECT_GT(MeanNCC(result.compensated, reference), MeanNCC(simulation.sequence, reference));
  // The residual registration finds much less motion in the compensated frames.
  std::cout << "mean displacement before " << result.reduction.before << " mm, after " << result.reduction.after
            << " mm (" << result.reduction.reductionPercent << " % less)" << std::endl;
  EXPECT_GT(result.reduction.before, 0.1);
  EXPECT_GT(result.reduction.reductionPercent, 50.0);
  EXPECT_NEAR(result.reduction.reductionPercent, 100.0 * (1.0 - result.reduction.after / result.reduction.before), 1e-9);

  EXPECT_EQ(result.trackedBefore.size(), 24u);
  EXPECT_EQ(result.trackedBefore[12], 0.0);
  EXPECT_EQ(result.trackedAfter.size(), 24u);

  // Progress: every frame of both stages, increasing, ending at 1.
  std::size_t registration = 0;
  std::size_t residual = 0;
  for (std::size_t i = 0; i < progress.size(); ++i)
  {
    if (i > 0)
    {
      EXPECT_GE(progress[i].fraction, progress[i - 1].fraction);
    }
    registration += progress[i].stage == CompensationProgress::Stage::Registration && progress[i].framesDone > 0;
    residual += progress[i].stage == CompensationProgress::Stage::Residual && progress[i].framesDone > 0;
  }
  EXPECT_EQ(registration, 23u);
  EXPECT_EQ(residual, 23u);
  ASSERT_FALSE(progress.empty());
  EXPECT_DOUBLE_EQ(progress.back().fraction, 1.0);
}

TEST(MotionCompensation, FrequencyMapOnlyWhenAsked)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 16));
  CompensationParameters parameters;
  parameters.method = "demons";
  parameters.computeResidual = false;
  const CompensationResult withMap = CompensateRespiratoryMotion(simulation.sequence, parameters);
  parameters.computeFrequencyMap = false;
  const CompensationResult withoutMap = CompensateRespiratoryMotion(simulation.sequence, parameters);
  ASSERT_TRUE(withMap.dominantFrequencyMap);
  EXPECT_TRUE(SameGrid(withMap.dominantFrequencyMap, simulation.sequence.frames[0]));
  EXPECT_FALSE(withoutMap.dominantFrequencyMap);
  EXPECT_EQ(withoutMap.respirationRate, withMap.respirationRate);
  EXPECT_EQ(withoutMap.spectrum.amplitude, withMap.spectrum.amplitude);
}

TEST(MotionCompensation, TrackedPointCurve)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Lung, 6));
  const auto & truth = simulation.groundTruth;
  itk::Point<double, 2> point;
  point[0] = -14.4 + 0.45 * 40;
  point[1] = 2.0 + 0.45 * 50;
  const auto curve = PointDisplacementCurve(truth, point);
  ASSERT_EQ(curve.size(), 6u);
  for (std::size_t i = 0; i < curve.size(); ++i)
  {
    EXPECT_NEAR(curve[i], truth.fields[i]->GetPixel({ { 40, 50 } }).GetNorm(), 1e-5);
  }
  const auto centre = GridCentre(truth.fields[0]);
  EXPECT_NEAR(centre[0], -14.4 + 0.45 * 31.5, 1e-9);
  EXPECT_NEAR(centre[1], 2.0 + 0.45 * 31.5, 1e-9);
  point[0] = 100.0;
  EXPECT_THROW(PointDisplacementCurve(truth, point), std::invalid_argument);
}

TEST(MotionCompensation, BadInputsFailBeforeAnyWork)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 3));
  CompensationParameters parameters;
  parameters.method = "demons";

  ImageSequence single;
  single.frames = { simulation.sequence.frames[0] };
  single.timestamps = { 0.0 };
  EXPECT_THROW(CompensateRespiratoryMotion(single, parameters), std::invalid_argument);
  EXPECT_THROW(CompensateRespiratoryMotion(ImageSequence{}, parameters), std::invalid_argument);

  parameters.referenceFrame = 3;
  EXPECT_THROW(CompensateRespiratoryMotion(simulation.sequence, parameters), std::invalid_argument);
  EXPECT_THROW(RegisterSequence(simulation.sequence, parameters), std::invalid_argument);
  parameters.referenceFrame = 0;

  ImageSequence frozen = simulation.sequence;
  frozen.timestamps.assign(3, 1.0);
  EXPECT_THROW(CompensateRespiratoryMotion(frozen, parameters), std::invalid_argument);

  parameters.trackPoint = itk::Point<double, 2>();
  (*parameters.trackPoint)[0] = -100.0;
  EXPECT_THROW(CompensateRespiratoryMotion(simulation.sequence, parameters), std::invalid_argument);
}

TEST(MotionCompensation, TheInputCheckRefusesWhatTheCompensationWouldAndAcceptsTheRest)
{
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(Breathing(Tissue::Liver, 3));
  CompensationParameters parameters;
  EXPECT_NO_THROW(CheckCompensationInput(InMemoryFrameSource(simulation.sequence), parameters));

  ImageSequence frozen = simulation.sequence;
  frozen.timestamps.assign(3, 1.0);
  EXPECT_THROW(CheckCompensationInput(InMemoryFrameSource(frozen), parameters), std::invalid_argument);
  parameters.frameRate = 8.0; // a given rate replaces the time stamps'
  EXPECT_NO_THROW(CheckCompensationInput(InMemoryFrameSource(frozen), parameters));

  parameters.referenceFrame = 3;
  EXPECT_THROW(CheckCompensationInput(InMemoryFrameSource(simulation.sequence), parameters), std::invalid_argument);
  parameters.referenceFrame = 0;

  // The first pixel's centre is inside, a point a pixel beyond it is not.
  const ImageType * reference = simulation.sequence.frames[0];
  parameters.trackPoint = reference->GetOrigin();
  EXPECT_NO_THROW(CheckCompensationInput(InMemoryFrameSource(simulation.sequence), parameters));
  (*parameters.trackPoint)[0] -= reference->GetSpacing()[0];
  EXPECT_THROW(CheckCompensationInput(InMemoryFrameSource(simulation.sequence), parameters), std::invalid_argument);
}

} // namespace
