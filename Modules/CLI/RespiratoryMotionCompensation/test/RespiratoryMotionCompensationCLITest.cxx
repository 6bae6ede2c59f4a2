#include "uraftModelFile.h"
#include "uraftRegistrationMetrics.h"
#include "uraftRespiratorySimulation.h"
#include "uraftImageIO.h"
#include "uraftSequenceIO.h"

#include "itkImageFileWriter.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <sys/wait.h>
#include <tuple>
#include <vector>

namespace
{

namespace fs = std::filesystem;
using namespace uraft;

struct Result
{
  int exitCode = -1;
  std::string out;
  std::string err;
};

std::string Read(const fs::path & path)
{
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> Lines(const std::string & text)
{
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
  {
    if (!line.empty())
    {
      lines.push_back(line);
    }
  }
  return lines;
}

std::vector<std::string> Split(const std::string & line)
{
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');)
  {
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',')
  {
    cells.emplace_back();
  }
  return cells;
}

/** The numeric return parameters ("not measured" ones are left out). */
std::map<std::string, double> ReturnParameters(const fs::path & file)
{
  std::map<std::string, double> values;
  for (const auto & line : Lines(Read(file)))
  {
    const auto equals = line.find(" = ");
    if (equals != std::string::npos && line.find("not measured") == std::string::npos)
    {
      values[line.substr(0, equals)] = std::stod(line.substr(equals + 3));
    }
  }
  return values;
}

std::string MissingModel()
{
  try
  {
    const auto path = DefaultModelPath();
    return fs::is_regular_file(path) ? std::string() : "model file " + path.string() + " does not exist";
  }
  catch (const std::exception & error)
  {
    return error.what();
  }
}

/** Written fields against a simulation's ground truth: the mean EPE and the mean true displacement, both over the
 *  frames but the reference, in mm. */
struct TruthComparison
{
  double fieldError = 0.0;
  double trueDisplacement = 0.0;
};

TruthComparison AgainstTruth(const DisplacementFieldSequence & fields, const RespiratorySimulation & simulation)
{
  TruthComparison result;
  const auto & truth = simulation.groundTruth.fields;
  EXPECT_EQ(fields.fields.size(), truth.size());
  const std::size_t frames = std::min(fields.fields.size(), truth.size());
  MetricRegion region;
  region.borderMargin = 4;
  for (std::size_t i = 1; i < frames; ++i)
  {
    result.fieldError += EndPointError(fields.fields[i], truth[i], region).mean / static_cast<double>(frames - 1);
    result.trueDisplacement += MeanDisplacementMagnitude(truth[i]) / static_cast<double>(frames - 1);
  }
  return result;
}

/** U-RAFT's fields' EPE as a share of the true motion on the 48-pixel test sequence: 0.24 today. */
constexpr double FieldErrorShare = 0.35;

class RespiratoryMotionCompensationCLI : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_Folder = fs::path(URAFT_BINARY_DIR) / "Testing" / "Temporary" / "RespiratoryMotionCompensationCLI" / info->name();
    fs::remove_all(m_Folder);
    fs::create_directories(m_Folder);
  }
  void TearDown() override
  {
    if (!HasFailure())
    {
      fs::remove_all(m_Folder);
    }
  }

  /** A tiny breathing lung sequence at 8 frames per second, written PLUS-style with time stamps (float pixels,
   *  or the 8-bit gray levels of a scanner's recording). */
  RespiratorySimulation Simulate(unsigned frames, const std::string & name = "input.igs.mha", bool asUInt8 = false,
                                 unsigned size = 48) const
  {
    RespiratorySimulationParameters p;
    p.width = size;
    p.height = size;
    p.spacing = 0.4;
    p.origin[0] = -9.6;
    p.origin[1] = 2.0;
    p.numberOfFrames = frames;
    p.frameRate = 8.0;
    p.respirationRate = 13.7;
    p.amplitude = 1.5;
    p.cycleVariability = 0.05;
    p.outOfPlane = 0.1;
    p.startPhase = 0.0;
    p.seed = 17;
    RespiratorySimulation simulation = SimulateRespiratoryUltrasound(p);
    WriteSequence(simulation.sequence, m_Folder / name, asUInt8);
    return simulation;
  }

  Result Run(const std::vector<std::string> & args) const
  {
    std::string command = std::string("'") + RESPIRATORY_MOTION_COMPENSATION_EXECUTABLE + "'";
    for (const auto & arg : args)
    {
      command += " '" + arg + "'";
    }
    const fs::path out = m_Folder / "stdout.txt";
    const fs::path err = m_Folder / "stderr.txt";
    command += " > '" + out.string() + "' 2> '" + err.string() + "' < /dev/null";
    const int status = std::system(command.c_str());
    Result r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Read(out);
    r.err = Read(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  std::string Path(const std::string & name) const { return (m_Folder / name).string(); }

  std::vector<std::string> AllOutputs() const
  {
    return { "--outputSequence",  Path("compensated.igs.mha"), "--outputDisplacementFieldSequence", Path("fields.mha"),
             "--outputTable",     Path("table.csv"),           "--outputSpectrum",                  Path("spectrum.csv"),
             "--outputReport",    Path("report"),              "--returnparameterfile",             Path("return.txt") };
  }

  /** Every entry of the test's folder, hidden ones included. */
  std::set<std::string> Entries() const
  {
    std::set<std::string> names;
    for (const auto & entry : fs::recursive_directory_iterator(m_Folder))
    {
      names.insert(fs::relative(entry.path(), m_Folder).string());
    }
    return names;
  }

  /** A bad run: the exit code of its kind of failure (2 for a usage error, 1 for bad input), a one-line error, and
   *  nothing written: the folder holds what it held before. */
  void ExpectCleanFailure(const std::vector<std::string> & args, int exitCode, const std::string & messagePart) const
  {
    const auto before = Entries();
    const Result r = Run(args);
    EXPECT_EQ(r.exitCode, exitCode) << r.err;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(messagePart), std::string::npos) << r.err;
    EXPECT_EQ(Entries(), before) << "the failed run left files behind";
  }

  fs::path m_Folder;
};

TEST_F(RespiratoryMotionCompensationCLI, EndToEndWritesEveryOutput)
{
  const RespiratorySimulation simulation = Simulate(40);
  std::vector<std::string> args = { "--inputSequence", Path("input.igs.mha"), "--registrationMethod",
                                    "diffeomorphicDemons" };
  const auto outputs = AllOutputs();
  args.insert(args.end(), outputs.begin(), outputs.end());
  const Result r = Run(args);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("respiration rate:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean displacement before:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<filter-end>"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("Registering frames"), std::string::npos) << r.err; // the progress bar

  // The compensated sequence: same frames, grid and time stamps.
  const ImageSequence compensated = ReadSequence(Path("compensated.igs.mha"));
  ASSERT_EQ(compensated.frames.size(), 40u);
  EXPECT_FALSE(compensated.fromUInt8); // float input, float output
  const auto & input = simulation.sequence;
  for (std::size_t i = 0; i < 40; i += 13)
  {
    EXPECT_NEAR(compensated.timestamps[i], input.timestamps[i], 1e-6);
    EXPECT_EQ(compensated.frames[i]->GetLargestPossibleRegion(), input.frames[0]->GetLargestPossibleRegion());
    for (unsigned d = 0; d < 2; ++d)
    {
      EXPECT_NEAR(compensated.frames[i]->GetSpacing()[d], input.frames[0]->GetSpacing()[d], 1e-9);
      EXPECT_NEAR(compensated.frames[i]->GetOrigin()[d], input.frames[0]->GetOrigin()[d], 1e-9);
    }
  }

  // The fields: one per frame on the reference grid, mm; the reference's is zero.
  const DisplacementFieldSequence fields = ReadDisplacementFieldSequence(Path("fields.mha"));
  ASSERT_EQ(fields.fields.size(), 40u);
  EXPECT_EQ(fields.fields[0]->GetPixel({ { 20, 20 } }).GetNorm(), 0.0);
  EXPECT_NEAR(fields.fields[0]->GetSpacing()[0], 0.4, 1e-9);
  EXPECT_NEAR(fields.fields[0]->GetOrigin()[0], -9.6, 1e-9);
  EXPECT_NEAR(fields.timestamps[39], input.timestamps[39], 1e-6);

  // The per-frame table.
  const auto table = Lines(Read(Path("table.csv")));
  ASSERT_EQ(table.size(), 41u);
  EXPECT_EQ(table[0], "index,time_s,mean_displacement_before_mm,residual_after_mm,tracked_before_mm,tracked_after_mm,"
                      "mean_confidence");
  for (std::size_t i = 1; i < table.size(); ++i)
  {
    const auto cells = Split(table[i]);
    ASSERT_EQ(cells.size(), 7u) << table[i]; // no confidence asked: its column stays empty
    EXPECT_EQ(std::stoul(cells[0]), i - 1);
    EXPECT_NEAR(std::stod(cells[1]), input.timestamps[i - 1], 1e-6);
    for (std::size_t c = 2; c < 6; ++c)
    {
      EXPECT_GE(std::stod(cells[c]), 0.0);
    }
  }

  // The spectrum: frequency, rate, amplitude up to the Nyquist frequency.
  const auto spectrum = Lines(Read(Path("spectrum.csv")));
  ASSERT_GT(spectrum.size(), 100u);
  EXPECT_EQ(spectrum[0], "frequency_hz,rate_breaths_per_min,amplitude_mm");
  EXPECT_NEAR(std::stod(Split(spectrum.back())[0]), 4.0, 1e-9);

  // The report's plots exist and are real pictures.
  for (const char * name : { "tracked_point_displacement.png", "mean_displacement.png", "spectrum.png",
                             "dominant_frequency_map.png", "frames.png" })
  {
    const fs::path png = m_Folder / "report" / name;
    ASSERT_TRUE(fs::exists(png)) << name;
    EXPECT_GT(fs::file_size(png), 5000u) << name;
    const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_GE(image.cols, 300) << name;
    EXPECT_GE(image.rows, 200) << name;
    cv::Scalar mean, deviation;
    cv::meanStdDev(image, mean, deviation);
    EXPECT_GT(deviation[0] + deviation[1] + deviation[2], 30.0) << name; // not blank
  }

  // The return parameters.
  const auto values = ReturnParameters(Path("return.txt"));
  for (const char * name :
       { "meanDisplacementBefore", "meanDisplacementAfter", "reductionPercent", "respirationRate", "dominantFrequency" })
  {
    EXPECT_EQ(values.count(name), 1u) << name;
  }
  EXPECT_LT(values.at("meanDisplacementAfter"), values.at("meanDisplacementBefore"));
  EXPECT_NEAR(values.at("respirationRate"), 60.0 * values.at("dominantFrequency"), 1e-6);

  // Against the truth: the written fields are the simulation's, and the mean displacement before compensation is
  // the true one (the rate of so short a sequence is measured in ModelQualityURAFTEndToEnd).
  const auto truth = AgainstTruth(fields, simulation);
  std::cout << "demons: fields' EPE " << truth.fieldError << " mm for a true mean displacement of "
            << truth.trueDisplacement << " mm\n";
  EXPECT_LT(truth.fieldError, 0.5 * truth.trueDisplacement);
  EXPECT_NEAR(values.at("meanDisplacementBefore"), truth.trueDisplacement, 0.25 * truth.trueDisplacement);
}

TEST_F(RespiratoryMotionCompensationCLI, PlainVolumeWithFrameRateReferenceAndTrackedPoint)
{
  // A plain 3-D volume (no time stamps): its third spacing, overridden by --frameRate.
  const RespiratorySimulation simulation = Simulate(12);
  auto writer = itk::ImageFileWriter<SequenceImageType>::New();
  writer->SetInput(StackFrames(simulation.sequence));
  writer->SetFileName(Path("volume.nrrd"));
  writer->Update();
  const Result r = Run({ "--inputSequence", Path("volume.nrrd"), "--registrationMethod", "demons", "--frameRate", "4",
                         "--referenceFrame", "5", "--trackPoint", "0.5,12.0", "--skipResidual", "--outputTable",
                         Path("table.csv"), "--returnparameterfile", Path("return.txt") });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto table = Lines(Read(Path("table.csv")));
  ASSERT_EQ(table.size(), 13u);
  EXPECT_NEAR(std::stod(Split(table[3])[1]) - std::stod(Split(table[1])[1]), 0.5, 1e-9); // 4 frames/s
  EXPECT_EQ(std::stod(Split(table[6])[2]), 0.0); // the reference frame 5 does not move
  EXPECT_EQ(Split(table[2])[3], "");            // no residual without the residual registration
  // Not measured, and said so, rather than a reduction of 0 % (so is the confidence, not asked for).
  const std::string returned = Read(Path("return.txt"));
  EXPECT_NE(returned.find("meanDisplacementAfter = not measured"), std::string::npos) << returned;
  EXPECT_NE(returned.find("reductionPercent = not measured"), std::string::npos) << returned;
  EXPECT_NE(r.out.find("after: not measured (--skipResidual), reduction: not measured"), std::string::npos) << r.out;
}

TEST_F(RespiratoryMotionCompensationCLI, TheConfidenceSequenceLiesOnTheReferenceGridAndFillsTheTable)
{
  Simulate(6);
  const Result r = Run({ "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "dis", "--skipResidual",
                         "--outputConfidenceSequence", Path("confidence.igs.mha"), "--outputTable", Path("table.csv"),
                         "--returnparameterfile", Path("return.txt") });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ImageSequence confidence = ReadSequence(Path("confidence.igs.mha"));
  const ImageSequence input = ReadSequence(Path("input.igs.mha"));
  ASSERT_EQ(confidence.frames.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i)
  {
    ASSERT_TRUE(SameGrid(confidence.frames[i], input.frames[0]));
    const float * values = confidence.frames[i]->GetBufferPointer();
    const std::size_t n = confidence.frames[i]->GetLargestPossibleRegion().GetNumberOfPixels();
    EXPECT_TRUE(std::all_of(values, values + n, [](float c) { return c >= 0.0f && c <= 1.0f; }));
    if (i == 0)
    {
      EXPECT_TRUE(std::all_of(values, values + n, [](float c) { return c == 1.0f; })); // the reference
    }
  }
  const auto table = Lines(Read(Path("table.csv")));
  EXPECT_EQ(Split(table[0]).back(), "mean_confidence");
  EXPECT_GT(std::stod(Split(table[3]).back()), 0.3);
  EXPECT_GT(ReturnParameters(Path("return.txt")).at("meanConfidence"), 0.3);
}

TEST_F(RespiratoryMotionCompensationCLI, AdaptationWorksOnACopyAndLeavesTheModelFile)
{
  Simulate(6, "input.igs.mha", false, 64); // adaptation crops 64 pixels at least
  fs::copy_file(DefaultModelPath(), Path("model.pt"));
  const std::string before = Read(Path("model.pt"));
  const Result r = Run({ "--inputSequence", Path("input.igs.mha"), "--model", Path("model.pt"), "--adaptationSteps", "2",
                         "--seed", "3", "--threads", "1", "--skipResidual", "--outputModel", Path("adapted.pt"),
                         "--outputDisplacementFieldSequence", Path("fields.mha") });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(Read(Path("model.pt")), before); // byte for byte
  const Model adapted = LoadModel(Path("adapted.pt"));
  const Model original = LoadModel(Path("model.pt"));
  EXPECT_EQ(adapted.metadata.trainingSteps, original.metadata.trainingSteps + 2);
  EXPECT_NE(adapted.metadata.trainingData.find("adapted for 2 steps"), std::string::npos);
  EXPECT_NE(adapted.metadata.trainingData.find("fine update adapted for 2 steps"), std::string::npos);
  EXPECT_EQ(ReadDisplacementFieldSequence(Path("fields.mha")).fields.size(), 6u);

  // The same seed gives the same adapted network and fine update, and the fine update did learn.
  const Result again = Run({ "--inputSequence", Path("input.igs.mha"), "--model", Path("model.pt"), "--adaptationSteps",
                             "2", "--seed", "3", "--threads", "1", "--skipResidual", "--outputModel", Path("again.pt") });
  ASSERT_EQ(again.exitCode, 0) << again.err;
  const Model repeated = LoadModel(Path("again.pt"));
  const auto first = adapted.network->named_parameters();
  for (const auto & parameter : repeated.network->named_parameters())
  {
    EXPECT_TRUE(torch::equal(parameter.value(), first[parameter.key()])) << parameter.key();
  }
  const auto firstFine = adapted.fineUpdate->named_parameters();
  const auto originalFine = original.fineUpdate->named_parameters();
  bool fineUpdateLearned = false;
  for (const auto & parameter : repeated.fineUpdate->named_parameters())
  {
    EXPECT_TRUE(torch::equal(parameter.value(), firstFine[parameter.key()])) << parameter.key();
    fineUpdateLearned = fineUpdateLearned || !torch::equal(parameter.value(), originalFine[parameter.key()]);
  }
  EXPECT_TRUE(fineUpdateLearned);

  // Adaptation is the U-RAFT model's.
  EXPECT_EQ(Run({ "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons", "--adaptationSteps", "2" })
              .exitCode,
            2);
}

TEST_F(RespiratoryMotionCompensationCLI, TheFineUpdateIsAdaptedAloneWhereAskedAndOnlyWhereTheModelHasOne)
{
  Simulate(6, "input.igs.mha", false, 64);
  const Result r = Run({ "--inputSequence", Path("input.igs.mha"), "--adaptationSteps", "0",
                         "--fineUpdateAdaptationSteps", "2", "--seed", "3", "--threads", "1", "--skipResidual",
                         "--outputModel", Path("fine.pt") });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Model adapted = LoadModel(Path("fine.pt"));
  const Model shipped = LoadModel(DefaultModelPath());
  EXPECT_EQ(adapted.metadata.trainingSteps, shipped.metadata.trainingSteps); // the network took no step
  const auto network = shipped.network->named_parameters();
  for (const auto & parameter : adapted.network->named_parameters())
  {
    EXPECT_TRUE(torch::equal(parameter.value(), network[parameter.key()])) << parameter.key();
  }
  EXPECT_NE(adapted.metadata.trainingData.find("fine update adapted for 2 steps"), std::string::npos);

  // The full model has no fine update: refused in one line, before any registration, and no model is written.
  const std::string full = ShippedModelPath(ShippedFullModelFileName).string();
  const Result refused = Run({ "--inputSequence", Path("input.igs.mha"), "--model", full, "--fineUpdateAdaptationSteps",
                               "2", "--outputModel", Path("none.pt") });
  EXPECT_NE(refused.exitCode, 0);
  EXPECT_NE(refused.err.find("the model has no fine update"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(Path("none.pt")));
}

TEST_F(RespiratoryMotionCompensationCLI, AnEightBitSequenceIsCompensatedIntoAnEightBitOne)
{
  Simulate(6, "bytes.igs.mha", true);
  const Result r = Run({ "--inputSequence", Path("bytes.igs.mha"), "--registrationMethod", "demons", "--skipResidual",
                         "--outputSequence", Path("compensated.igs.mha") });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(Read(Path("compensated.igs.mha")).find("ElementType = MET_UCHAR"), std::string::npos);
  const ImageSequence input = ReadSequence(Path("bytes.igs.mha"));
  const ImageSequence compensated = ReadSequence(Path("compensated.igs.mha"));
  ASSERT_EQ(compensated.frames.size(), 6u);
  EXPECT_TRUE(compensated.fromUInt8);
  // The reference frame is not moved: its gray levels come back exactly.
  const std::size_t pixels = input.frames[0]->GetLargestPossibleRegion().GetNumberOfPixels();
  EXPECT_TRUE(std::equal(input.frames[0]->GetBufferPointer(), input.frames[0]->GetBufferPointer() + pixels,
                         compensated.frames[0]->GetBufferPointer()));
  EXPECT_EQ(compensated.timestamps, input.timestamps);
}

TEST_F(RespiratoryMotionCompensationCLI, OneFrameSequenceFailsCleanly)
{
  Simulate(1, "single.igs.mha");
  auto args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("single.igs.mha"), "--registrationMethod", "demons" });
  ExpectCleanFailure(args, 1, "frame");
}

TEST_F(RespiratoryMotionCompensationCLI, NonPositiveFrameRateFailsCleanly)
{
  Simulate(6);
  for (const char * rate : { "0", "-8" })
  {
    auto args = AllOutputs();
    args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                                "--frameRate", rate });
    ExpectCleanFailure(args, 2, "frame");
  }
}

TEST_F(RespiratoryMotionCompensationCLI, ReferenceFrameOutOfRangeFailsCleanly)
{
  Simulate(6);
  // Beyond the sequence (the compensation's check), then below 0 (the XML's constraint).
  for (const auto & [reference, exitCode, text] :
       { std::tuple{ "6", 1, "reference frame 6 is out of range" }, std::tuple{ "-1", 2, "referenceFrame" } })
  {
    auto args = AllOutputs();
    args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                                "--referenceFrame", reference });
    ExpectCleanFailure(args, exitCode, text);
  }
}

TEST_F(RespiratoryMotionCompensationCLI, OtherBadInputsFailCleanly)
{
  Simulate(6);
  auto args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("missing.igs.mha"), "--registrationMethod", "demons" });
  ExpectCleanFailure(args, 1, "missing.igs.mha");

  args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "bspline" });
  ExpectCleanFailure(args, 2, "bspline");

  args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                              "--trackPoint", "500,500" });
  ExpectCleanFailure(args, 1, "outside");

  args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                              "--trackPoint", "1,2,3" });
  ExpectCleanFailure(args, 2, "trackPoint");
}

TEST_F(RespiratoryMotionCompensationCLI, URAFTWithAMissingModelFailsCleanly)
{
  Simulate(6);
  auto args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--model", Path("nothing.pt") });
  ExpectCleanFailure(args, 1, "nothing.pt");
}

TEST_F(RespiratoryMotionCompensationCLI, ModelQualityURAFTEndToEnd)
{
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  // 30 s: enough breaths for the rate to be measured within half a breath per minute. Against the truth; the
  // pipeline over an untrained network is the control of URAFTNetworkAcceptance.CompensationOwesItsAccuracyToTheNetwork.
  const RespiratorySimulation simulation = Simulate(240);
  std::vector<std::string> args = { "--inputSequence", Path("input.igs.mha") }; // uraft is the default method
  const auto outputs = AllOutputs();
  args.insert(args.end(), outputs.begin(), outputs.end());
  const Result r = Run(args);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto values = ReturnParameters(Path("return.txt"));
  EXPECT_TRUE(fs::exists(m_Folder / "report" / "frames.png"));
  const auto truth = AgainstTruth(ReadDisplacementFieldSequence(Path("fields.mha")), simulation);
  std::cout << "U-RAFT: fields' EPE " << truth.fieldError << " mm for a true mean displacement of "
            << truth.trueDisplacement << " mm; rate " << values.at("respirationRate") << " breaths/min (true "
            << simulation.respirationRate << ")\n";
  EXPECT_LT(truth.fieldError, FieldErrorShare * truth.trueDisplacement);
  EXPECT_NEAR(values.at("respirationRate"), simulation.respirationRate, 0.5);
  EXPECT_NEAR(values.at("meanDisplacementBefore"), truth.trueDisplacement, 0.25 * truth.trueDisplacement);
}

} // namespace
