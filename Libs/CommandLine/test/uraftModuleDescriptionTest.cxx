#include "uraftModuleDescription.h"
#include "uraftTestModule.h"

#include <gtest/gtest.h>

#include <stdexcept>

using uraft::cli::ModuleDescription;
using uraft::cli::ParameterDescription;

namespace
{

ModuleDescription WithParameters(const std::string & parameters)
{
  return ModuleDescription::Parse("<executable><title>T</title><parameters>" + parameters +
                                  "</parameters></executable>");
}

std::string ParseError(const std::string & xml)
{
  try
  {
    ModuleDescription::Parse(xml);
  }
  catch (const std::runtime_error & error)
  {
    return error.what();
  }
  return "no error";
}

} // namespace

TEST(CommandLineModuleDescription, ReadsModuleInformation)
{
  const ModuleDescription module = ModuleDescription::Parse(TestModuleXML);
  EXPECT_EQ(module.category, "Registration.Ultrasound");
  EXPECT_EQ(module.title, "Test Registration");
  EXPECT_NE(module.description.find("fixed one & reports"), std::string::npos);
  EXPECT_EQ(module.version, "1.2.3");
  EXPECT_EQ(module.documentationUrl, "https://example.org/uraft");
  EXPECT_EQ(module.license, "Apache 2.0");
  EXPECT_EQ(module.contributor, "U-RAFT");
  EXPECT_EQ(module.acknowledgements, "Built on RAFT.");
}

TEST(CommandLineModuleDescription, ReadsGroups)
{
  const ModuleDescription module = ModuleDescription::Parse(TestModuleXML);
  ASSERT_EQ(module.groups.size(), 3u);
  EXPECT_EQ(module.groups[0].label, "Input/Output");
  EXPECT_EQ(module.groups[0].description, "Images and results.");
  EXPECT_FALSE(module.groups[0].advanced);
  EXPECT_TRUE(module.groups[1].advanced);
  EXPECT_EQ(module.groups[1].parameters.size(), 16u);
  EXPECT_EQ(module.Parameters().size(), 26u);
}

TEST(CommandLineModuleDescription, ReadsEveryParameterKind)
{
  const ModuleDescription module = ModuleDescription::Parse(TestModuleXML);
  const std::vector<std::string> expected{ "image",          "image",           "transform",
                                           "image",          "file",            "directory",
                                           "table",          "geometry",        "integer",
                                           "float",          "double",          "boolean",
                                           "boolean",        "string",          "point",
                                           "region",         "integer-vector",  "float-vector",
                                           "double-vector",  "string-vector",   "string-enumeration",
                                           "integer-enumeration", "float-enumeration", "double-enumeration",
                                           "double",         "integer" };
  const auto parameters = module.Parameters();
  for (size_t i = 0; i < expected.size(); ++i)
  {
    EXPECT_EQ(parameters[i]->tag, expected[i]) << parameters[i]->name;
  }
}

TEST(CommandLineModuleDescription, ReadsParameterFields)
{
  const ModuleDescription module = ModuleDescription::Parse(TestModuleXML);
  const ParameterDescription * fixed = module.Find("fixedImage");
  ASSERT_NE(fixed, nullptr);
  EXPECT_EQ(fixed->label, "Fixed image");
  EXPECT_EQ(fixed->description, "Reference frame.");
  EXPECT_EQ(fixed->index, 0);
  EXPECT_EQ(fixed->channel, "input");
  EXPECT_EQ(fixed->type, "scalar");
  EXPECT_EQ(fixed->fileExtensions, ".mha,.nrrd");
  EXPECT_FALSE(fixed->defaultValue);

  const ParameterDescription * transform = module.Find("outputTransform");
  ASSERT_NE(transform, nullptr);
  EXPECT_EQ(transform->flag, "t");
  EXPECT_EQ(transform->longflag, "outputTransform");
  EXPECT_EQ(transform->type, "nonlinear");
  EXPECT_EQ(transform->reference, "fixedImage");
  EXPECT_EQ(transform->index, -1);
  EXPECT_TRUE(transform->IsOutputPath());

  const ParameterDescription * iterations = module.Find("iterations");
  ASSERT_NE(iterations, nullptr);
  EXPECT_EQ(iterations->flag, "i");                     // leading dash dropped
  EXPECT_EQ(module.Find("warpedImage")->longflag, "warped"); // leading dashes dropped
  EXPECT_EQ(iterations->defaultValue.value_or(""), "12");
  EXPECT_EQ(iterations->minimum.value_or(0), 1);
  EXPECT_EQ(iterations->maximum.value_or(0), 64);
  EXPECT_EQ(iterations->step.value_or(0), 1);

  EXPECT_TRUE(module.Find("checkpoints")->multiple);
  EXPECT_EQ(module.Find("levels")->elements, (std::vector<std::string>{ "1", "2", "4" }));
  EXPECT_EQ(module.Find("mode")->elements, (std::vector<std::string>{ "unsupervised", "supervised" }));
  EXPECT_EQ(module.Find("missing"), nullptr);
}

TEST(CommandLineModuleDescription, ClassifiesParameters)
{
  const ModuleDescription module = ModuleDescription::Parse(TestModuleXML);
  EXPECT_TRUE(module.Find("meanDisplacement")->IsReturnParameter());
  EXPECT_TRUE(module.Find("frameCount")->IsReturnParameter());
  EXPECT_FALSE(module.Find("outputTransform")->IsReturnParameter());
  EXPECT_FALSE(module.Find("iterations")->IsReturnParameter());

  for (const char * name : { "outputTransform", "warpedImage", "workDirectory", "metricsTable" })
  {
    EXPECT_TRUE(module.Find(name)->IsOutputPath()) << name;
  }
  for (const char * name : { "fixedImage", "checkpoints", "surface", "device", "meanDisplacement" })
  {
    EXPECT_FALSE(module.Find(name)->IsOutputPath()) << name;
  }
  for (const char * name : { "seed", "roi", "patchSize", "spacing", "weights", "labels" })
  {
    EXPECT_TRUE(module.Find(name)->IsVector()) << name;
  }
  EXPECT_FALSE(module.Find("iterations")->IsVector());
}

TEST(CommandLineModuleDescription, SwitchWithoutDefaultIsOff)
{
  const ModuleDescription module = ModuleDescription::Parse(TestModuleXML);
  EXPECT_EQ(module.Find("useGPU")->defaultValue.value_or(""), "false");
  EXPECT_EQ(module.Find("normalize")->defaultValue.value_or(""), "true");
}

TEST(CommandLineModuleDescription, RejectsBadDescriptions)
{
  EXPECT_NE(ParseError("<executable><title>").find("malformed XML"), std::string::npos);
  EXPECT_NE(ParseError("<module/>").find("<executable>"), std::string::npos);
  EXPECT_NE(ParseError("<executable><parameters><integer><longflag>n</longflag></integer></parameters>"
                       "</executable>")
              .find("no <name>"),
            std::string::npos);
  EXPECT_NE(ParseError("<executable><parameters><widget><name>w</name></widget></parameters></executable>")
              .find("unknown parameter kind <widget>"),
            std::string::npos);
  EXPECT_THROW(WithParameters("<integer><name>n</name></integer>"), std::runtime_error); // no flag or index
  EXPECT_THROW(WithParameters("<integer><name>n</name><longflag>help</longflag></integer>"), std::runtime_error);
  EXPECT_THROW(WithParameters("<string-enumeration><name>e</name><longflag>e</longflag></string-enumeration>"),
               std::runtime_error);
  EXPECT_THROW(WithParameters("<integer><name>a</name><longflag>x</longflag></integer>"
                              "<integer><name>b</name><longflag>x</longflag></integer>"),
               std::runtime_error);
  EXPECT_THROW(WithParameters("<integer><name>a</name><longflag>a</longflag></integer>"
                              "<integer><name>a</name><longflag>b</longflag></integer>"),
               std::runtime_error);
  EXPECT_THROW(WithParameters("<image><name>a</name><index>1</index></image>"), std::runtime_error); // gap
  const std::string badDefault =
    ParseError("<executable><parameters><integer><name>n</name><longflag>n</longflag><default>many</default>"
               "<constraints><minimum>1</minimum></constraints></integer></parameters></executable>");
  EXPECT_NE(badDefault.find("invalid <default>"), std::string::npos) << badDefault;
  EXPECT_THROW(WithParameters("<integer><name>n</name><longflag>n</longflag><default>0</default>"
                              "<constraints><minimum>1</minimum></constraints></integer>"),
               std::runtime_error);
}

TEST(CommandLineModuleDescription, UsageListsEveryFlag)
{
  const ModuleDescription module = ModuleDescription::Parse(TestModuleXML);
  const std::string usage = module.Usage("TestRegistration");
  EXPECT_NE(usage.find("Test Registration"), std::string::npos);
  EXPECT_NE(usage.find("1.2.3"), std::string::npos);
  EXPECT_NE(usage.find("Usage: TestRegistration [options] <fixedImage> <movingImage>"), std::string::npos);
  for (const ParameterDescription * parameter : module.Parameters())
  {
    if (!parameter->longflag.empty())
    {
      EXPECT_NE(usage.find("--" + parameter->longflag), std::string::npos) << parameter->longflag;
    }
    if (!parameter->flag.empty())
    {
      EXPECT_NE(usage.find("-" + parameter->flag + ", --"), std::string::npos) << parameter->flag;
    }
    // Index parameters by name, return parameters in their own section.
    if (parameter->index >= 0 || parameter->IsReturnParameter())
    {
      EXPECT_NE(usage.find(parameter->name), std::string::npos) << parameter->name;
    }
  }
  for (const char * text : { "Input/Output:", "Network (advanced):", "Default: 12.", "Range: 1 to 64.",
                             "One of: unsupervised, supervised.", "<unsupervised|supervised>", "--help", "--xml",
                             "--echo", "--returnparameterfile", "Returned values", "https://example.org/uraft",
                             "--normalize=false turns it off", "Moving image. Required argument." })
  {
    EXPECT_NE(usage.find(text), std::string::npos) << text;
  }
  // The usage is wrapped for an 80-column terminal.
  size_t start = 0;
  for (size_t end = usage.find('\n'); end != std::string::npos; start = end + 1, end = usage.find('\n', start))
  {
    EXPECT_LE(end - start, 80u) << usage.substr(start, end - start);
  }
}
