#include "uraftRegistrationMethods.h"

#include "uraftImageIO.h"
#include "uraftRegistrationMetrics.h"
#include "uraftSyntheticImages.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace
{

using namespace uraft;
using uraft::synthetic::Grid;

using Case = uraft::synthetic::BumpCase;

/** A speckle texture moved by a smooth bump of 2.5 mm (about 8 pixels). */
Case MakeCase()
{
  return uraft::synthetic::MakeBumpCase(Grid());
}

MetricRegion Inner()
{
  MetricRegion region;
  region.borderMargin = 8;
  return region;
}

RegistrationMethodSettings TwoThreads()
{
  RegistrationMethodSettings settings;
  settings.uraft.threads = 2;
  return settings;
}

class EveryMethod : public ::testing::TestWithParam<std::string>
{};

TEST_P(EveryMethod, RecoversAKnownDeformationOnTheFixedGrid)
{
  const RegistrationMethodSettings settings = TwoThreads();
  if (const std::string why = RegistrationMethodUnavailability(GetParam(), settings); !why.empty())
  {
    GTEST_SKIP() << GetParam() << ": " << why;
  }
  const Case c = MakeCase();
  auto method = CreateRegistrationMethod(GetParam(), settings);
  const auto field = method->Register(c.fixed, c.moving, nullptr);
  ASSERT_TRUE(SameGrid(field, c.fixed));
  const double identity = MeanDisplacementMagnitude(c.truth, Inner());
  const double error = MeanEndPointError(field, c.truth, Inner());
  std::cout << RegistrationMethodLabel(GetParam()) << ": EPE " << error << " mm of " << identity << " mm\n";
  EXPECT_LT(error, 0.4 * identity);

  // A copy is independent and computes the same field.
  const auto copy = method->Clone(1)->Register(c.fixed, c.moving, nullptr);
  EXPECT_NEAR(MeanEndPointError(copy, field, Inner()), 0.0, GetParam() == "elastix" ? 0.05 : 1e-3);
}

TEST_P(EveryMethod, AWarmStartAtTheTruthStaysNearIt)
{
  const RegistrationMethodSettings settings = TwoThreads();
  if (const std::string why = RegistrationMethodUnavailability(GetParam(), settings); !why.empty())
  {
    GTEST_SKIP() << GetParam() << ": " << why;
  }
  auto method = CreateRegistrationMethod(GetParam(), settings);
  if (!method->WarmStarts())
  {
    GTEST_SKIP() << GetParam() << " does not start from a field";
  }
  const Case c = MakeCase();
  const double cold = MeanEndPointError(method->Register(c.fixed, c.moving, nullptr), c.truth, Inner());
  const double warm = MeanEndPointError(method->Register(c.fixed, c.moving, c.truth), c.truth, Inner());
  EXPECT_LE(warm, cold + 0.02) << "from the truth " << warm << " mm, from zero " << cold << " mm";
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMethod,
                         ::testing::Values("uraft", "demons", "symmetricDemons", "diffeomorphicDemons", "dis",
                                           "farneback", "elastix"),
                         [](const auto & info) { return info.param; });

TEST(RegistrationMethods, TheRegistryListsEveryMethodWithALabel)
{
  std::vector<std::string> keys;
  for (const auto & method : RegistrationMethods())
  {
    keys.push_back(method.key);
    EXPECT_EQ(RegistrationMethodLabel(method.key), method.label);
  }
  EXPECT_EQ(keys, (std::vector<std::string>{ "uraft", "demons", "symmetricDemons", "diffeomorphicDemons", "dis",
                                             "farneback", "elastix" }));
  EXPECT_EQ(RegistrationMethodLabel("bspline"), "bspline");
}

TEST(RegistrationMethods, AnUnknownNameIsRefusedWithTheKnownOnes)
{
  EXPECT_EQ(RegistrationMethodUnavailability("bspline", {}), "unknown method");
  try
  {
    CreateRegistrationMethod("bspline", {});
    FAIL() << "an unknown method was created";
  }
  catch (const std::invalid_argument & error)
  {
    EXPECT_NE(std::string(error.what()).find("expected uraft, demons,"), std::string::npos) << error.what();
  }
}

TEST(RegistrationMethods, AMissingModelFileMakesURAFTUnavailable)
{
  RegistrationMethodSettings settings;
  settings.uraft.modelFileName = "/nonexistent/model.pt";
  EXPECT_EQ(RegistrationMethodUnavailability("uraft", settings), "model file /nonexistent/model.pt does not exist");
  EXPECT_THROW(CreateRegistrationMethod("uraft", settings), std::runtime_error);
}

TEST(RegistrationMethods, URAFTRegistersOneFramePerCPUThreadAndTheOthersOneAtATime)
{
  const RegistrationMethodSettings settings = TwoThreads();
  EXPECT_EQ(CreateRegistrationMethod("uraft", settings)->ConcurrentFrames(2), 2u);
  EXPECT_EQ(CreateRegistrationMethod("uraft", settings)->ConcurrentFrames(32), 8u);
  EXPECT_EQ(CreateRegistrationMethod("diffeomorphicDemons", settings)->ConcurrentFrames(2), 1u);
  EXPECT_EQ(CreateRegistrationMethod("dis", settings)->ConcurrentFrames(2), 1u);
}

TEST(RegistrationMethods, OpenCVMethodsResampleAMovingImageOnAnotherGrid)
{
  const Case c = MakeCase();
  Grid shifted;
  shifted.origin[0] += 0.3 * 3; // three pixels
  auto moving = uraft::synthetic::MakeSpeckleImage(shifted);
  auto method = CreateRegistrationMethod("dis", {});
  const auto field = method->Register(c.fixed, moving, nullptr);
  EXPECT_TRUE(SameGrid(field, c.fixed));
}

} // namespace
