#include "uraftModelFile.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSequenceIO.h"

#include "itkImageFileWriter.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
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

std::map<std::string, double> ReturnParameters(const fs::path & file)
{
  std::map<std::string, double> values;
  for (const auto & line : Lines(Read(file)))
  {
    const auto equals = line.find(" = ");
    if (equals != std::string::npos)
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
  RespiratorySimulation Simulate(unsigned frames, const std::string & name = "input.igs.mha", bool asUInt8 = false) const
  {
    RespiratorySimulationParameters p;
    p.width = 48;
    p.height = 48;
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

  /** A bad run: a one-line error, an exit code in 1..127, and nothing written. */
  void ExpectCleanFailure(const Result & r, const std::string & messagePart) const
  {
    EXPECT_GE(r.exitCode, 1) << r.err;
    EXPECT_LE(r.exitCode, 127) << r.err;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(messagePart), std::string::npos) << r.err;
    for (const char * name : { "compensated.igs.mha", "fields.mha", "table.csv", "spectrum.csv", "report", "return.txt" })
    {
      EXPECT_FALSE(fs::exists(m_Folder / name)) << name;
    }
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
  EXPECT_EQ(table[0], "index,time_s,mean_displacement_before_mm,residual_after_mm,tracked_before_mm,tracked_after_mm");
  for (std::size_t i = 1; i < table.size(); ++i)
  {
    const auto cells = Split(table[i]);
    ASSERT_EQ(cells.size(), 6u) << table[i];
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
  EXPECT_GT(values.at("meanDisplacementBefore"), 0.2);
  EXPECT_LT(values.at("meanDisplacementAfter"), values.at("meanDisplacementBefore"));
  EXPECT_GT(values.at("reductionPercent"), 30.0);
  EXPECT_NEAR(values.at("respirationRate"), 60.0 * values.at("dominantFrequency"), 1e-6);
  EXPECT_GT(values.at("respirationRate"), 4.0);
  EXPECT_LT(values.at("respirationRate"), 40.0);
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
  EXPECT_EQ(ReturnParameters(Path("return.txt")).at("reductionPercent"), 0.0);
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
  ExpectCleanFailure(Run(args), "frame");
}

TEST_F(RespiratoryMotionCompensationCLI, NonPositiveFrameRateFailsCleanly)
{
  Simulate(6);
  for (const char * rate : { "0", "-8" })
  {
    auto args = AllOutputs();
    args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                                "--frameRate", rate });
    ExpectCleanFailure(Run(args), "frame");
  }
}

TEST_F(RespiratoryMotionCompensationCLI, ReferenceFrameOutOfRangeFailsCleanly)
{
  Simulate(6);
  for (const char * reference : { "6", "-1" })
  {
    auto args = AllOutputs();
    args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                                "--referenceFrame", reference });
    ExpectCleanFailure(Run(args), "referenceFrame");
  }
}

TEST_F(RespiratoryMotionCompensationCLI, OtherBadInputsFailCleanly)
{
  Simulate(6);
  auto args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("missing.igs.mha"), "--registrationMethod", "demons" });
  ExpectCleanFailure(Run(args), "missing.igs.mha");

  args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "bspline" });
  ExpectCleanFailure(Run(args), "bspline");

  args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                              "--trackPoint", "500,500" });
  ExpectCleanFailure(Run(args), "outside");

  args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--registrationMethod", "demons",
                              "--trackPoint", "1,2,3" });
  ExpectCleanFailure(Run(args), "trackPoint");
}

TEST_F(RespiratoryMotionCompensationCLI, URAFTWithAMissingModelFailsCleanly)
{
  Simulate(6);
  auto args = AllOutputs();
  args.insert(args.begin(), { "--inputSequence", Path("input.igs.mha"), "--model", Path("nothing.pt") });
  ExpectCleanFailure(Run(args), "nothing.pt");
}

TEST_F(RespiratoryMotionCompensationCLI, ModelQualityURAFTEndToEnd)
{
  if (const std::string missing = MissingModel(); !missing.empty())
  {
    GTEST_SKIP() << "no U-RAFT model: " << missing;
  }
  Simulate(16);
  std::vector<std::string> args = { "--inputSequence", Path("input.igs.mha") }; // uraft is the default method
  const auto outputs = AllOutputs();
  args.insert(args.end(), outputs.begin(), outputs.end());
  const Result r = Run(args);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto values = ReturnParameters(Path("return.txt"));
  EXPECT_GT(values.at("reductionPercent"), 30.0);
  EXPECT_TRUE(fs::exists(m_Folder / "report" / "frames.png"));
}

} // namespace
