#include "uraftURAFTSettingsArguments.h"

#include "uraftModuleBlockExpectations.h"

#include <gtest/gtest.h>

using namespace uraft;
using namespace uraft::cli;

namespace
{

const std::string LiveModule = "Modules/CLI/LiveRespiratoryMotionCompensation/LiveRespiratoryMotionCompensation.xml";

const std::vector<std::string> RegisteringModules{
  "Modules/CLI/URAFTRegistration/URAFTRegistration.xml",
  "Modules/CLI/RespiratoryMotionCompensation/RespiratoryMotionCompensation.xml", LiveModule,
  "Testing/Benchmark/URAFTBenchmark.xml"
};

Arguments Parse(const std::vector<std::string> & args)
{
  const ModuleDescription description = DescriptionOf(RegisteringModules[0]);
  std::vector<std::string> flagged{ "--fixedVolume", "a.mha", "--movingVolume", "b.mha" };
  flagged.insert(flagged.end(), args.begin(), args.end());
  return ParseArguments(description, flagged);
}

} // namespace

TEST(URAFTSettingsArguments, EveryRegisteringModuleDeclaresTheSameBlock)
{
  // The benchmark measures on two threads by default, and its model is uraftSmall's; the live module refines by DIS,
  // since the fine update does not keep up with 30 frames/s on two cores.
  ExpectSameBlock(RegisteringModules, URAFTSettingsParameters, [](const std::string & module, std::string_view name) {
    return (module.find("Benchmark") != std::string::npos && (name == "threads" || name == "model")) ||
           (module == LiveModule && name == "fieldRefinement");
  });
  EXPECT_EQ(DescriptionOf(LiveModule).Find("fieldRefinement")->defaultValue, "dis");
}

TEST(URAFTSettingsArguments, DefaultsAreTheSettingsDefaults)
{
  const URAFTSettings read = ReadURAFTSettings(Parse({}));
  const URAFTSettings defaults;
  EXPECT_EQ(read.modelFileName, defaults.modelFileName);
  EXPECT_EQ(read.device, defaults.device);
  EXPECT_EQ(read.threads, defaults.threads);
  EXPECT_EQ(read.iterations, defaults.iterations);
  EXPECT_EQ(read.zeroMotionCalibration, defaults.zeroMotionCalibration);
  EXPECT_EQ(read.fineUpdate, defaults.fineUpdate);
  EXPECT_EQ(read.precision, defaults.precision);
  EXPECT_EQ(read.networkScale, defaults.networkScale);
  EXPECT_EQ(read.residualPasses, defaults.residualPasses);
  EXPECT_EQ(read.fieldRefinement.method, defaults.fieldRefinement.method);
  EXPECT_EQ(read.fieldRefinement.denseInverseSearch.preset, defaults.fieldRefinement.denseInverseSearch.preset);
}

TEST(URAFTSettingsArguments, ReadsEveryParameter)
{
  const URAFTSettings read = ReadURAFTSettings(
    Parse({ "--model", "m.pt", "--device", "cuda", "--threads", "3", "--iterations", "6", "--skipZeroMotionCalibration",
            "--skipFineUpdate", "--precision", "float32", "--networkScale", "0.75", "--residualPasses", "1", "--fieldRefinement", "none" }));
  EXPECT_EQ(read.modelFileName, "m.pt");
  EXPECT_EQ(read.device, "cuda");
  EXPECT_EQ(read.threads, 3);
  EXPECT_EQ(read.iterations, 6u);
  EXPECT_FALSE(read.zeroMotionCalibration);
  EXPECT_FALSE(read.fineUpdate);
  EXPECT_EQ(read.precision, InferencePrecision::Float32);
  EXPECT_EQ(read.networkScale, 0.75);
  EXPECT_EQ(read.residualPasses, 1);
  EXPECT_EQ(read.fieldRefinement.method, FieldRefinement::None);
}

TEST(URAFTSettingsArguments, ValuesOutOfRangeAreUsageErrors)
{
  EXPECT_THROW(ReadURAFTSettings(Parse({ "--residualPasses", "-2" })), UsageError);
}
