#include "uraftRegistrationMethodArguments.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace uraft;
using namespace uraft::cli;

namespace
{

const char * const MethodChoosingModules[] = {
  "Modules/CLI/URAFTRegistration/URAFTRegistration.xml",
  "Modules/CLI/RespiratoryMotionCompensation/RespiratoryMotionCompensation.xml"
};

ModuleDescription Description(const std::string & relativePath)
{
  std::ifstream file(std::string(URAFT_SOURCE_DIR) + "/" + relativePath);
  std::ostringstream xml;
  xml << file.rdbuf();
  return ModuleDescription::Parse(xml.str());
}

Arguments Parse(const std::vector<std::string> & args)
{
  std::vector<std::string> flagged{ "--fixedVolume", "a.mha", "--movingVolume", "b.mha" };
  flagged.insert(flagged.end(), args.begin(), args.end());
  return ParseArguments(Description(MethodChoosingModules[0]), flagged);
}

} // namespace

TEST(RegistrationMethodArguments, EveryModuleChoosingAMethodDeclaresTheSameBlock)
{
  const ModuleDescription reference = Description(MethodChoosingModules[0]);
  for (const char * module : MethodChoosingModules)
  {
    const ModuleDescription description = Description(module);
    for (const std::string_view name : RegistrationMethodParameters)
    {
      const ParameterDescription * parameter = description.Find(name);
      ASSERT_NE(parameter, nullptr) << module << " does not declare " << name;
      const ParameterDescription * expected = reference.Find(name);
      EXPECT_EQ(parameter->tag, expected->tag) << module << ": " << name;
      EXPECT_EQ(parameter->elements, expected->elements) << module << ": " << name;
      EXPECT_EQ(parameter->minimum, expected->minimum) << module << ": " << name;
      EXPECT_EQ(parameter->maximum, expected->maximum) << module << ": " << name;
      EXPECT_EQ(parameter->defaultValue, expected->defaultValue) << module << ": " << name;
    }
  }
}

TEST(RegistrationMethodArguments, TheModulesOfferEveryMethodOfTheRegistry)
{
  std::vector<std::string> keys;
  for (const auto & method : RegistrationMethods())
  {
    keys.push_back(method.key);
  }
  const ModuleDescription description = Description(MethodChoosingModules[0]);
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
