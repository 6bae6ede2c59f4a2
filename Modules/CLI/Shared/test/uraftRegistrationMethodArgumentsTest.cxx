#include "uraftRegistrationMethodArguments.h"

#include "uraftModuleBlockExpectations.h"

#include <gtest/gtest.h>

using namespace uraft;
using namespace uraft::cli;

namespace
{

const std::vector<std::string> MethodChoosingModules{
  "Modules/CLI/URAFTRegistration/URAFTRegistration.xml",
  "Modules/CLI/RespiratoryMotionCompensation/RespiratoryMotionCompensation.xml",
  "Modules/CLI/LiveRespiratoryMotionCompensation/LiveRespiratoryMotionCompensation.xml"
};

Arguments Parse(const std::vector<std::string> & args)
{
  std::vector<std::string> flagged{ "--fixedVolume", "a.mha", "--movingVolume", "b.mha" };
  flagged.insert(flagged.end(), args.begin(), args.end());
  return ParseArguments(DescriptionOf(MethodChoosingModules[0]), flagged);
}

} // namespace

TEST(RegistrationMethodArguments, EveryModuleChoosingAMethodDeclaresTheSameBlock)
{
  ExpectSameBlock(MethodChoosingModules, RegistrationMethodParameters);
}

TEST(RegistrationMethodArguments, TheModulesOfferEveryMethodOfTheRegistry)
{
  std::vector<std::string> keys;
  for (const auto & method : RegistrationMethods())
  {
    keys.push_back(method.key);
  }
  const ModuleDescription description = DescriptionOf(MethodChoosingModules[0]);
  const ParameterDescription * method = description.Find("registrationMethod");
  ASSERT_NE(method, nullptr);
  EXPECT_EQ(method->elements, keys);
  EXPECT_EQ(method->defaultValue, "uraft");
}

TEST(RegistrationMethodArguments, DefaultsAreTheSettingsDefaults)
{
  const RegistrationMethodSettings read = ReadRegistrationMethodSettings(Parse({}));
  const DemonsParameters defaults;
  EXPECT_EQ(read.demons.iterations, defaults.iterations);
  EXPECT_EQ(read.demons.fieldSmoothingSigma, defaults.fieldSmoothingSigma);
  EXPECT_EQ(read.demons.speckleSmoothingSigma, defaults.speckleSmoothingSigma);
  EXPECT_EQ(read.uraft.iterations, URAFTSettings().iterations);
}

TEST(RegistrationMethodArguments, IterationsApplyToEveryPyramidLevelOfTheDemons)
{
  const RegistrationMethodSettings read = ReadRegistrationMethodSettings(
    Parse({ "--registrationMethod", "demons", "--iterations", "7", "--fieldSmoothingSigma", "1.5",
            "--speckleSmoothingSigma", "0" }));
  EXPECT_EQ(read.demons.iterations, (std::vector<unsigned int>(DemonsParameters().iterations.size(), 7u)));
  EXPECT_EQ(read.demons.fieldSmoothingSigma, 1.5);
  EXPECT_EQ(read.demons.speckleSmoothingSigma, 0.0);
  EXPECT_EQ(read.uraft.iterations, 7u);
}
