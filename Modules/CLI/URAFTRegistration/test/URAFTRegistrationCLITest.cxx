#include "uraftImageIO.h"
#include "uraftImageSimilarity.h"
#include "uraftModelFile.h"
#include "uraftRAFT.h"
#include "uraftRegistrationMetrics.h"
#include "uraftSyntheticImages.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <algorithm>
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
    lines.push_back(line);
  }
  return lines;
}

class RegistrationCLI : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_Folder = fs::path(URAFT_BINARY_DIR) / "Testing" / "Temporary" / "URAFTRegistrationCLI" / info->name();
    fs::remove_all(m_Folder);
    fs::create_directories(m_Folder);

    // Non-unit spacing, an offset origin; fixed = Warp(moving, truth) so that fixed(x) = moving(x + u(x)).
    synthetic::Grid grid;
    grid.nx = 120;
    grid.ny = 104;
    grid.spacing[0] = 0.3;
    grid.spacing[1] = 0.25;
    grid.origin[0] = -20.0;
    grid.origin[1] = 12.5;
    m_Moving = synthetic::MakeSpeckleImage(grid, 11);
    const auto centre = synthetic::Centre(m_Moving);
    const double centreMm[2] = { centre[0], centre[1] };
    const double amplitude[2] = { -1.6, 1.4 };
    m_Truth = synthetic::MakeBumpField(m_Moving, centreMm, amplitude, 6.0);
    m_Fixed = synthetic::Warp(m_Moving, m_Truth);
    WriteImage(m_Fixed, m_Folder / "fixed.mha");
    WriteImage(m_Moving, m_Folder / "moving.mha");
  }
  void TearDown() override
  {
    if (!HasFailure())
    {
      fs::remove_all(m_Folder);
    }
  }

  Result Run(const std::vector<std::string> & args) const
  {
    std::string command = std::string("'") + URAFT_REGISTRATION_EXECUTABLE + "'";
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

  std::string In(const char * name) const { return (m_Folder / name).string(); }

  MetricRegion Inner() const
  {
    MetricRegion region;
    region.borderMargin = 8;
    return region;
  }

  fs::path m_Folder;
  ImageType::Pointer m_Fixed;
  ImageType::Pointer m_Moving;
  DisplacementFieldType::Pointer m_Truth;
};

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

TEST_F(RegistrationCLI, EveryMethodOfTheRegistryCanBeChosen)
{
  // OpenCV's DIS, one of the methods the benchmark compares, from the same registry as the network and the demons.
  const Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"),
                         "--outputDisplacementFieldVolume", In("dis.mha"), "--registrationMethod", "dis" });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto field = ReadDisplacementField(m_Folder / "dis.mha");
  ASSERT_TRUE(SameGrid(field, m_Fixed));
  EXPECT_LT(MeanEndPointError(field, m_Truth, Inner()), 0.4 * MeanDisplacementMagnitude(m_Truth, Inner()));
}

TEST_F(RegistrationCLI, TheConfidenceLiesOnTheFixedGrid)
{
  const Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"),
                         "--outputConfidenceVolume", In("confidence.mha"), "--registrationMethod", "dis",
                         "--returnparameterfile", In("results.txt") });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto confidence = ReadImage(m_Folder / "confidence.mha");
  ASSERT_TRUE(SameGrid(confidence, m_Fixed));
  const float * values = confidence->GetBufferPointer();
  const std::size_t n = confidence->GetLargestPossibleRegion().GetNumberOfPixels();
  EXPECT_TRUE(std::all_of(values, values + n, [](float c) { return c >= 0.0f && c <= 1.0f; }));
  EXPECT_GT(ReturnParameters(m_Folder / "results.txt").at("meanConfidence"), 0.5); // a smooth, recoverable bump
}

TEST_F(RegistrationCLI, FieldAlignsImagesInPhysicalSpace)
{
  const Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"),
                         "--outputDisplacementFieldVolume", In("field.mha"), "--outputVolume", In("warped.mha"),
                         "--registrationMethod", "diffeomorphicDemons", "--returnparameterfile", In("results.txt") });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("<filter-start>"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<filter-progress>"), std::string::npos);
  EXPECT_NE(r.out.find("<filter-end>"), std::string::npos);

  // The written field, applied with itk::WarpImageFilter, aligns the moving image with the fixed one.
  const auto field = ReadDisplacementField(m_Folder / "field.mha");
  ASSERT_TRUE(SameGrid(field, m_Fixed));
  const auto warped = synthetic::Warp(m_Moving, field);
  const double before = NormalizedCrossCorrelation(m_Fixed, m_Moving, Inner());
  const double after = NormalizedCrossCorrelation(m_Fixed, warped, Inner());
  auto zero = DisplacementFieldType::New();
  zero->CopyInformation(field);
  zero->SetRegions(field->GetLargestPossibleRegion());
  zero->Allocate();
  zero->FillBuffer(VectorType(0.0f));
  const double identityEPE = MeanEndPointError(zero, m_Truth, Inner());
  const double epe = MeanEndPointError(field, m_Truth, Inner());
  std::cout << "CLI round trip: NCC " << before << " -> " << after << ", EPE " << epe << " mm (identity "
            << identityEPE << " mm)\n";
  EXPECT_GT(after, before + 0.5 * (1.0 - before));
  EXPECT_LT(epe, 0.4 * identityEPE);

  // The warped image it wrote is the same warp.
  const auto written = ReadImage(m_Folder / "warped.mha");
  ASSERT_TRUE(SameGrid(written, m_Fixed));
  EXPECT_GT(NormalizedCrossCorrelation(written, warped), 0.9999);

  const auto values = ReturnParameters(m_Folder / "results.txt");
  ASSERT_EQ(values.count("meanDisplacement"), 1u) << Read(m_Folder / "results.txt");
  EXPECT_NEAR(values.at("meanDisplacement"), MeanDisplacementMagnitude(field), 1e-4);
  EXPECT_NEAR(values.at("nccBefore"), NormalizedCrossCorrelation(m_Fixed, m_Moving), 1e-4);
  EXPECT_NEAR(values.at("ncc"), NormalizedCrossCorrelation(m_Fixed, warped), 1e-4);
  EXPECT_GT(values.at("ncc"), values.at("nccBefore"));
  EXPECT_LT(values.at("foldingPercentage"), 0.5);
}

TEST_F(RegistrationCLI, TransformOutputAndOptions)
{
  // Moving image on a grid of its own (NRRD), every demons variant's name, an .h5 transform, a thread count.
  synthetic::Grid other;
  other.nx = 150;
  other.ny = 140;
  other.spacing[0] = other.spacing[1] = 0.27;
  other.origin[0] = -22.0;
  other.origin[1] = 10.0;
  auto movingGrid = synthetic::Allocate<ImageType>(other);
  WriteImage(ResampleOntoGrid(m_Moving, movingGrid), m_Folder / "moving.nrrd");
  for (const char * method : { "demons", "symmetricDemons" })
  {
    const Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.nrrd"),
                           "--outputDisplacementFieldVolume", In("field.h5"), "--registrationMethod", method,
                           "--iterations", "25", "--threads", "1" });
    ASSERT_EQ(r.exitCode, 0) << method << ": " << r.err;
    const auto field = ReadDisplacementField(m_Folder / "field.h5");
    ASSERT_TRUE(SameGrid(field, m_Fixed));
    auto zero = DisplacementFieldType::New();
    zero->CopyInformation(field);
    zero->SetRegions(field->GetLargestPossibleRegion());
    zero->Allocate();
    zero->FillBuffer(VectorType(0.0f));
    const double epe = MeanEndPointError(field, m_Truth, Inner());
    const double identity = MeanEndPointError(zero, m_Truth, Inner());
    std::cout << method << " through the CLI (.h5): EPE " << epe << " mm (identity " << identity << " mm)\n";
    EXPECT_LT(epe, 0.4 * identity) << method;
  }
}

void ExpectOneErrorLine(const Result & r)
{
  const auto lines = Lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("URAFTRegistration: error: ", 0), 0u) << lines[0];
}

TEST_F(RegistrationCLI, MissingInputFails)
{
  const Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("absent.mha"),
                         "--outputDisplacementFieldVolume", In("field.mha"), "--outputVolume", In("warped.mha") });
  EXPECT_EQ(r.exitCode, 1);
  ExpectOneErrorLine(r);
  EXPECT_NE(r.err.find("absent.mha"), std::string::npos) << r.err;
  // No output, no temporary file left behind: only the inputs remain.
  std::vector<std::string> names;
  for (const auto & entry : fs::directory_iterator(m_Folder))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{ "fixed.mha", "moving.mha" }));
}

TEST_F(RegistrationCLI, ForeignModelFileFailsClearly)
{
  std::ofstream(m_Folder / "foreign.pt") << "not a model\n";
  const Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"),
                         "--outputDisplacementFieldVolume", In("field.mha"), "--registrationMethod", "uraft",
                         "--model", In("foreign.pt") });
  EXPECT_EQ(r.exitCode, 1);
  ExpectOneErrorLine(r);
  EXPECT_NE(r.err.find("not a U-RAFT model file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(m_Folder / "field.mha"));
}

TEST_F(RegistrationCLI, ModelQualityNetworkFieldAlignsImagesInPhysicalSpace)
{
  if (!fs::exists(fs::path(URAFT_BINARY_DIR) / "share" / "URAFT" / "Models" / "uraft-small.pt"))
  {
    GTEST_SKIP() << "no shipped model in the build tree";
  }
  const Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"),
                         "--outputDisplacementFieldVolume", In("field.mha"), "--threads", "2" });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto field = ReadDisplacementField(m_Folder / "field.mha");
  ASSERT_TRUE(SameGrid(field, m_Fixed));
  auto zero = DisplacementFieldType::New();
  zero->CopyInformation(field);
  zero->SetRegions(field->GetLargestPossibleRegion());
  zero->Allocate();
  zero->FillBuffer(VectorType(0.0f));
  const double epe = MeanEndPointError(field, m_Truth, Inner());
  const double identity = MeanEndPointError(zero, m_Truth, Inner());
  std::cout << "uraft through the CLI: EPE " << epe << " mm (identity " << identity << " mm)\n";
  EXPECT_LT(epe, 0.045); // today's 0.037 mm; over an untrained network the refinement does as well, which
                         // URAFTNetworkAcceptance states as a failing target

  // The network alone against its control, the same network untrained: the shipped one must do clearly better.
  torch::manual_seed(0);
  SaveModel(UntrainedCopy(LoadModel(fs::path(URAFT_BINARY_DIR) / "share" / "URAFT" / "Models" / "uraft-small.pt")),
            m_Folder / "untrained.pt");
  auto networkAlone = [&](std::vector<std::string> model) {
    std::vector<std::string> args{ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"),
                                   "--outputDisplacementFieldVolume", In("alone.mha"), "--fieldRefinement", "none",
                                   "--threads", "2" };
    args.insert(args.end(), model.begin(), model.end());
    const Result run = Run(args);
    EXPECT_EQ(run.exitCode, 0) << run.err;
    return MeanEndPointError(ReadDisplacementField(m_Folder / "alone.mha"), m_Truth, Inner());
  };
  const double shipped = networkAlone({});
  const double control = networkAlone({ "--model", In("untrained.pt") });
  std::cout << "the network alone: EPE " << shipped << " mm, untrained " << control << " mm\n";
  EXPECT_LT(shipped, 0.07); // today's 0.059 mm (untrained 0.65 mm); on this bump the fine update does worse than
                            // the two residual passes it replaced (0.046 mm)
  EXPECT_LT(1.25 * shipped, control) << "the untrained network does as well";
}

TEST_F(RegistrationCLI, ZeroMotionCalibrationIsOnUnlessSkipped)
{
  if (!fs::exists(fs::path(URAFT_BINARY_DIR) / "share" / "URAFT" / "Models" / "uraft-small.pt"))
  {
    GTEST_SKIP() << "no shipped model in the build tree";
  }
  auto still = [&](bool skip) {
    // The network's field as it is: dense inverse search would find the still pair still either way, and the
    // calibration does not cover the fine update's own answer to it (0.008 mm here).
    std::vector<std::string> args{ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("fixed.mha"),
                                   "--outputDisplacementFieldVolume", In("still.mha"), "--threads", "2",
                                   "--fieldRefinement", "none", "--skipFineUpdate", "--returnparameterfile",
                                   In("still.txt") };
    if (skip)
    {
      args.push_back("--skipZeroMotionCalibration");
    }
    const Result r = Run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return ReturnParameters(m_Folder / "still.txt")["meanDisplacement"];
  };
  // A still pair: exactly no motion with the calibration, the network's own steady answer without it.
  EXPECT_LT(still(false), 1e-6);
  EXPECT_GT(still(true), 1e-4);
}

TEST_F(RegistrationCLI, UsageErrors)
{
  // No output at all, and an unknown method: usage errors (exit code 2).
  Result r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha") });
  EXPECT_EQ(r.exitCode, 2);
  ExpectOneErrorLine(r);
  r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"), "--outputVolume", In("w.mha"),
            "--registrationMethod", "bspline" });
  EXPECT_EQ(r.exitCode, 2);
  ExpectOneErrorLine(r);
  // An output of a type the module cannot write is refused before any work, and no output of the run is left.
  const fs::path out = m_Folder / "outputs";
  fs::create_directories(out);
  r = Run({ "--fixedVolume", In("fixed.mha"), "--movingVolume", In("moving.mha"), "--outputDisplacementFieldVolume",
            (out / "f.mha").string(), "--outputVolume", (out / "w.xyz").string() });
  EXPECT_EQ(r.exitCode, 2);
  ExpectOneErrorLine(r);
  EXPECT_NE(r.err.find("unsupported file type"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(out)) << "a failed run left files behind";
  // The description is valid and describes the module.
  r = Run({ "--xml" });
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("<category>Registration.U-RAFT</category>"), std::string::npos);
}

} // namespace
