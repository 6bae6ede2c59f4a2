#include "uraftCommandLine.h"
#include "uraftTestModule.h"

#include <gtest/gtest.h>

using uraft::cli::Arguments;
using uraft::cli::ModuleDescription;
using uraft::cli::ParseArguments;
using uraft::cli::UsageError;

namespace
{

class CommandLineParseArguments : public ::testing::Test
{
protected:
  Arguments Parse(std::vector<std::string> args) const
  {
    return ParseArguments(m_Module, args);
  }
  /** Parses `args` with the two required positional images in front. */
  Arguments ParseWithImages(std::vector<std::string> args) const
  {
    args.insert(args.begin(), { "fixed.mha", "moving.mha" });
    return Parse(args);
  }
  /** The UsageError message for `args`, which must fail. */
  std::string Error(std::vector<std::string> args) const
  {
    args.insert(args.begin(), { "fixed.mha", "moving.mha" });
    try
    {
      Parse(args);
    }
    catch (const UsageError & error)
    {
      const std::string message = error.what();
      EXPECT_EQ(message.find('\n'), std::string::npos);
      return message;
    }
    ADD_FAILURE() << "no UsageError";
    return {};
  }

  const ModuleDescription m_Module = ModuleDescription::Parse(TestModuleXML);
};

} // namespace

TEST_F(CommandLineParseArguments, UsesDefaults)
{
  const Arguments arguments = ParseWithImages({});
  EXPECT_EQ(arguments.GetInt("iterations"), 12);
  EXPECT_DOUBLE_EQ(arguments.GetDouble("smoothness"), 0.5);
  EXPECT_FALSE(arguments.GetBool("useGPU"));
  EXPECT_TRUE(arguments.GetBool("normalize"));
  EXPECT_EQ(arguments.GetString("device"), "cpu");
  EXPECT_EQ(arguments.GetIntVector("patchSize"), (std::vector<int>{ 64, 64 }));
  EXPECT_EQ(arguments.GetDoubleVector("weights"), (std::vector<double>{ 1.0, 0.5 }));
  EXPECT_EQ(arguments.GetString("mode"), "unsupervised");
  EXPECT_EQ(arguments.GetInt("levels"), 2);
  EXPECT_FALSE(arguments.WasGiven("iterations"));
  EXPECT_TRUE(arguments.HasValue("iterations"));
  EXPECT_FALSE(arguments.HasValue("learningRate"));
}

TEST_F(CommandLineParseArguments, ReadsIndexParameters)
{
  const Arguments arguments = ParseWithImages({ "--iterations", "3" });
  EXPECT_EQ(arguments.GetString("fixedImage"), "fixed.mha");
  EXPECT_EQ(arguments.GetString("movingImage"), "moving.mha");
  EXPECT_TRUE(arguments.WasGiven("fixedImage"));
  // Flags and positional arguments may be mixed.
  const Arguments mixed = Parse({ "--iterations", "3", "a.mha", "-g", "b.mha" });
  EXPECT_EQ(mixed.GetString("movingImage"), "b.mha");
  EXPECT_TRUE(mixed.GetBool("useGPU"));
  // After "--" everything is positional.
  EXPECT_EQ(Parse({ "--", "-a.mha", "-b.mha" }).GetString("fixedImage"), "-a.mha");
}

TEST_F(CommandLineParseArguments, MissingOrExtraIndexParameters)
{
  EXPECT_THROW(Parse({}), UsageError);
  try
  {
    Parse({ "fixed.mha" });
    FAIL();
  }
  catch (const UsageError & error)
  {
    EXPECT_STREQ(error.what(), "missing required argument <movingImage>");
  }
  EXPECT_EQ(Error({ "third.mha" }), "unexpected argument 'third.mha'");
}

TEST_F(CommandLineParseArguments, AcceptsAllFlagSpellings)
{
  EXPECT_EQ(ParseWithImages({ "--iterations", "5" }).GetInt("iterations"), 5);
  EXPECT_EQ(ParseWithImages({ "--iterations=6" }).GetInt("iterations"), 6);
  EXPECT_EQ(ParseWithImages({ "-i", "7" }).GetInt("iterations"), 7);
  EXPECT_EQ(ParseWithImages({ "-i=8" }).GetInt("iterations"), 8);
  EXPECT_EQ(ParseWithImages({ "--warped", "w.mha" }).GetString("warpedImage"), "w.mha");
  EXPECT_EQ(ParseWithImages({ "-t", "t.h5" }).GetString("outputTransform"), "t.h5");
  EXPECT_EQ(ParseWithImages({ "--device=cuda:0" }).GetString("device"), "cuda:0");
  EXPECT_EQ(ParseWithImages({ "--device=" }).GetString("device"), "");
  EXPECT_EQ(ParseWithImages({ "--device=a=b" }).GetString("device"), "a=b");
  EXPECT_DOUBLE_EQ(ParseWithImages({ "--learningRate", "-1e-4" }).GetDouble("learningRate"), -1e-4);
  EXPECT_TRUE(ParseWithImages({ "--iterations", "5" }).WasGiven("iterations"));
}

TEST_F(CommandLineParseArguments, BooleansAreSwitches)
{
  EXPECT_TRUE(ParseWithImages({ "--gpu" }).GetBool("useGPU"));
  EXPECT_TRUE(ParseWithImages({ "-g" }).GetBool("useGPU"));
  EXPECT_TRUE(ParseWithImages({ "--gpu=true" }).GetBool("useGPU"));
  EXPECT_FALSE(ParseWithImages({ "--gpu=false" }).GetBool("useGPU"));
  EXPECT_FALSE(ParseWithImages({ "--normalize=false" }).GetBool("normalize"));
  EXPECT_FALSE(ParseWithImages({ "--normalize=0" }).GetBool("normalize"));
  // A switch does not take the next argument: here it is the positional image.
  const Arguments arguments = Parse({ "--gpu", "fixed.mha", "moving.mha" });
  EXPECT_TRUE(arguments.GetBool("useGPU"));
  EXPECT_EQ(arguments.GetString("fixedImage"), "fixed.mha");
  EXPECT_EQ(Error({ "--gpu=maybe" }), "--gpu expects true or false, got 'maybe'");
}

TEST_F(CommandLineParseArguments, ReadsVectors)
{
  const Arguments arguments = ParseWithImages({ "--patchSize", "32,48", "--spacing=0.1, 0.2", "--seed", "1,-2,3.5",
                                                "--roi", "0,0,0,5,5,5", "--labels", "liver,,lung" });
  EXPECT_EQ(arguments.GetIntVector("patchSize"), (std::vector<int>{ 32, 48 }));
  EXPECT_EQ(arguments.GetDoubleVector("spacing"), (std::vector<double>{ 0.1, 0.2 }));
  EXPECT_EQ(arguments.GetDoubleVector("seed"), (std::vector<double>{ 1, -2, 3.5 }));
  EXPECT_EQ(arguments.GetDoubleVector("roi").size(), 6u);
  EXPECT_EQ(arguments.GetStringVector("labels"), (std::vector<std::string>{ "liver", "", "lung" }));
  EXPECT_EQ(Error({ "--patchSize", "32,x" }), "--patchSize expects comma-separated integers, got '32,x'");
  EXPECT_EQ(Error({ "--spacing", "0.1,,0.2" }), "--spacing expects comma-separated numbers, got '0.1,,0.2'");
  EXPECT_EQ(Error({ "--patchSize", "32,4" }), "--patchSize must be at least 8, got 4");
}

TEST_F(CommandLineParseArguments, MultipleParametersAccumulate)
{
  const Arguments arguments = ParseWithImages({ "--checkpoint", "a.pt", "--checkpoint=b.pt" });
  EXPECT_EQ(arguments.GetStringVector("checkpoints"), (std::vector<std::string>{ "a.pt", "b.pt" }));
  EXPECT_EQ(Error({ "--iterations", "1", "--iterations", "2" }), "--iterations is given more than once");
}

TEST_F(CommandLineParseArguments, ChecksEnumerations)
{
  EXPECT_EQ(ParseWithImages({ "--mode", "supervised" }).GetString("mode"), "supervised");
  EXPECT_EQ(ParseWithImages({ "--levels", "4" }).GetInt("levels"), 4);
  EXPECT_EQ(ParseWithImages({ "--levels", "04" }).GetString("levels"), "4"); // the declared spelling
  EXPECT_DOUBLE_EQ(ParseWithImages({ "--scale", "0.250" }).GetDouble("scale"), 0.25);
  EXPECT_DOUBLE_EQ(ParseWithImages({ "--gamma=0.9" }).GetDouble("gamma"), 0.9);
  EXPECT_EQ(Error({ "--mode", "Supervised" }), "--mode must be one of unsupervised, supervised; got 'Supervised'");
  EXPECT_EQ(Error({ "--levels", "3" }), "--levels must be one of 1, 2, 4; got '3'");
  EXPECT_EQ(Error({ "--scale", "1" }), "--scale must be one of 0.25, 0.5; got '1'");
  EXPECT_EQ(Error({ "--gamma", "x" }), "--gamma must be one of 0.8, 0.9; got 'x'");
}

TEST_F(CommandLineParseArguments, ChecksNumbersAndConstraints)
{
  EXPECT_EQ(Error({ "--iterations", "abc" }), "--iterations expects an integer, got 'abc'");
  EXPECT_EQ(Error({ "--iterations", "2.5" }), "--iterations expects an integer, got '2.5'");
  EXPECT_EQ(Error({ "--iterations", "99999999999" }), "--iterations expects an integer, got '99999999999'");
  EXPECT_EQ(Error({ "-i", "0" }), "--iterations must be at least 1, got 0");
  EXPECT_EQ(Error({ "--iterations=65" }), "--iterations must be at most 64, got 65");
  EXPECT_EQ(Error({ "--smoothness", "-0.5" }), "--smoothness must be at least 0, got -0.5");
  EXPECT_EQ(Error({ "--learningRate", "fast" }), "--learningRate expects a number, got 'fast'");
  EXPECT_EQ(Error({ "--learningRate", "nan" }), "--learningRate expects a number, got 'nan'");
  EXPECT_EQ(Error({ "--learningRate", "1e-3x" }), "--learningRate expects a number, got '1e-3x'");
  EXPECT_EQ(ParseWithImages({ "--iterations", "64" }).GetInt("iterations"), 64);
  EXPECT_EQ(ParseWithImages({ "--iterations", "+2" }).GetInt("iterations"), 2);
  EXPECT_EQ(Error({ "--warped=" }), "--warped expects a path, got an empty value");
}

TEST_F(CommandLineParseArguments, RejectsUnknownFlagsAndMissingValues)
{
  EXPECT_EQ(Error({ "--colour" }), "unknown flag --colour");
  EXPECT_EQ(Error({ "--iteration", "3" }), "unknown flag --iteration (did you mean --iterations?)");
  EXPECT_EQ(Error({ "-z" }), "unknown flag -z");
  EXPECT_EQ(Error({ "--iterations" }), "missing value for --iterations");
  EXPECT_EQ(Error({ "--device", "--gpu" }), "missing value for --device");
  EXPECT_EQ(Error({ "-t" }), "missing value for -t");
}

TEST_F(CommandLineParseArguments, MissingRequiredParameterOnAccess)
{
  const Arguments arguments = ParseWithImages({});
  try
  {
    arguments.GetDouble("learningRate");
    FAIL();
  }
  catch (const UsageError & error)
  {
    EXPECT_STREQ(error.what(), "missing required parameter --learningRate");
  }
  EXPECT_THROW(arguments.GetString("outputTransform"), UsageError);
  EXPECT_THROW(arguments.GetDoubleVector("spacing"), UsageError);
  // A name the description does not declare is a programming error.
  EXPECT_THROW(arguments.GetInt("nonexistent"), std::logic_error);
  EXPECT_THROW(arguments.WasGiven("nonexistent"), std::logic_error);
}

TEST_F(CommandLineParseArguments, ReturnValues)
{
  Arguments arguments = ParseWithImages({});
  arguments.SetReturnValue("meanDisplacement", 0.25);
  arguments.SetReturnValue("frameCount", std::string("12"));
  EXPECT_EQ(arguments.ReturnValues().at("meanDisplacement"), "0.25");
  EXPECT_EQ(arguments.ReturnValues().at("frameCount"), "12");
  EXPECT_THROW(arguments.SetReturnValue("iterations", 3.0), std::logic_error);
  EXPECT_THROW(arguments.SetReturnValue("nonexistent", 3.0), std::logic_error);
}

TEST_F(CommandLineParseArguments, HandBuiltArgumentsAreConverted)
{
  const Arguments arguments(m_Module, { { "iterations", "seven" }, { "seed", "1,2" } });
  EXPECT_THROW(arguments.GetInt("iterations"), UsageError);
  EXPECT_EQ(arguments.GetDoubleVector("seed"), (std::vector<double>{ 1, 2 }));
}
