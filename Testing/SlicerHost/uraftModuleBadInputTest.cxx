// Bad and unusual input of each module in turn, run as a Slicer-like host runs it. A failure must be one clear
// line on stderr with an exit code of 1 to 127 and leave no output behind; unusual but legal input (constant or
// tiny images, frames on different grids) may succeed, but then with readable, finite outputs.

#include "uraftHostFixture.h"

#include "uraftImageIO.h"
#include "uraftSequenceIO.h"

#include <cmath>
#include <limits>
#include <random>

namespace
{

using namespace uraft;
using namespace uraft::host;

/** A 2-D image of nx x ny pixels of speckle-like noise in [0, 255] (or `value` everywhere when given). */
ImageType::Pointer MakeImage(unsigned nx, unsigned ny, double spacing = 0.2, double originX = 0.0,
                             std::optional<float> value = std::nullopt, unsigned seed = 1)
{
  auto image = ImageType::New();
  ImageType::SizeType size = { { nx, ny } };
  image->SetRegions(size);
  const double spacings[2] = { spacing, spacing };
  image->SetSpacing(spacings);
  const double origin[2] = { originX, 0.0 };
  image->SetOrigin(origin);
  image->Allocate();
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 255.0f);
  float * buffer = image->GetBufferPointer();
  for (size_t i = 0; i < size_t(nx) * ny; ++i)
  {
    buffer[i] = value ? *value : uniform(random);
  }
  return image;
}

/** The test's module; skips the test when it is not built. */
const DiscoveredModule * Require(const std::string & name)
{
  return FindModule(name);
}

#define REQUIRE_MODULE(name)                                                                                       \
  const DiscoveredModule * module = Require(name);                                                                 \
  if (!module)                                                                                                     \
  {                                                                                                                \
    GTEST_SKIP() << name << " is not in " << ModuleFolder();                                                       \
  }                                                                                                                \
  ASSERT_TRUE(module->parseError.empty()) << module->parseError

/** A valid command line of `module` with some parameters replaced, run in a fresh folder. */
struct Case
{
  explicit Case(const DiscoveredModule & m) : module(m), commandLine(ValidCommandLine(m, folder)) {}
  ProcessResult Run(double timeout = 900.0) { return host::RunHosted(module, commandLine, folder, timeout); }
  fs::path In(const std::string & name) const { return folder.In() / name; }

  const DiscoveredModule & module;
  RunFolder folder;
  CommandLine commandLine;
};

/** The name of the first parameter of `module` whose lower-case name contains `part`, or empty. */
std::string ParameterNamed(const DiscoveredModule & module, const std::string & part)
{
  for (const cli::ParameterDescription * p : module.description.Parameters())
  {
    std::string name = p->name;
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    if (!p->IsReturnParameter() && name.find(part) != std::string::npos)
    {
      return p->name;
    }
  }
  return {};
}

/** The first input parameter holding an image sequence, or empty. */
std::string SequenceInput(const DiscoveredModule & module)
{
  for (const cli::ParameterDescription * p : module.description.Parameters())
  {
    if (p->channel == "input" && KindOf(*p) == DataKind::Sequence)
    {
      return p->name;
    }
  }
  return {};
}

ImageSequence MakeSequence(unsigned frames, unsigned nx, unsigned ny, std::optional<float> value = std::nullopt,
                           double interval = 0.125)
{
  ImageSequence sequence;
  for (unsigned k = 0; k < frames; ++k)
  {
    sequence.frames.push_back(MakeImage(nx, ny, 0.2, 0.0, value, k + 1));
    sequence.timestamps.push_back(k * interval);
  }
  return sequence;
}

// ---- URAFTRegistration

TEST(URAFTRegistrationBadInput, VolumeWhereA2DImageIsExpected)
{
  REQUIRE_MODULE("URAFTRegistration");
  for (const char * input : { "fixedVolume", "movingVolume" })
  {
    SCOPED_TRACE(input);
    Case c(*module);
    c.commandLine.Set(input, HostData::Get().Sequence().string());
    const ProcessResult result = c.Run();
    EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 1));
    EXPECT_NE(result.err.find("3-D"), std::string::npos) << result.err;
  }
}

TEST(URAFTRegistrationBadInput, CorruptModelFile)
{
  REQUIRE_MODULE("URAFTRegistration");
  Case c(*module);
  std::string bytes(4096, '\0');
  std::mt19937 random(5);
  for (char & byte : bytes)
  {
    byte = static_cast<char>(random() & 0xff);
  }
  WriteText(c.In("bad.pt"), bytes);
  c.commandLine.Set("registrationMethod", "uraft");
  c.commandLine.Set("model", c.In("bad.pt").string());
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

TEST(URAFTRegistrationBadInput, ForeignFileAsModel)
{
  REQUIRE_MODULE("URAFTRegistration");
  Case c(*module);
  // A valid file of another kind under the model's extension.
  fs::copy_file(HostData::Get().Frame(false), c.In("image.pt"));
  c.commandLine.Set("registrationMethod", "uraft");
  c.commandLine.Set("model", c.In("image.pt").string());
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

TEST(URAFTRegistrationBadInput, TruncatedModelFile)
{
  REQUIRE_MODULE("URAFTRegistration");
  const fs::path model = HostData::Get().Model();
  if (model.empty())
  {
    GTEST_SKIP() << "URAFTTrain is not built: no model to truncate";
  }
  Case c(*module);
  Truncate(model, c.In("truncated.pt"), 0.5);
  c.commandLine.Set("registrationMethod", "uraft");
  c.commandLine.Set("model", c.In("truncated.pt").string());
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

TEST(URAFTRegistrationBadInput, MissingModelFile)
{
  REQUIRE_MODULE("URAFTRegistration");
  Case c(*module);
  c.commandLine.Set("registrationMethod", "uraft");
  c.commandLine.Set("model", c.In("no-such-model.pt").string());
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

TEST(URAFTRegistrationBadInput, UraftMethodWithoutModel)
{
  REQUIRE_MODULE("URAFTRegistration");
  Case c(*module);
  c.commandLine.Set("registrationMethod", "uraft");
  c.commandLine.Unset("model");
  // Either the model shipped with the project is used or the run says that a model is needed.
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(URAFTRegistrationBadInput, NoOutputRequested)
{
  REQUIRE_MODULE("URAFTRegistration");
  Case c(*module);
  c.commandLine.Unset("outputDisplacementFieldVolume");
  c.commandLine.Unset("outputVolume");
  c.commandLine.Unset("outputConfidenceVolume");
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 2));
}

TEST(URAFTRegistrationBadInput, MissingRequiredInput)
{
  REQUIRE_MODULE("URAFTRegistration");
  Case c(*module);
  c.commandLine.Unset("movingVolume");
  const ProcessResult result = c.Run();
  EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 2));
  EXPECT_NE(result.err.find("movingVolume"), std::string::npos) << result.err;
}

TEST(URAFTRegistrationBadInput, NaNPixels)
{
  REQUIRE_MODULE("URAFTRegistration");
  for (const char * input : { "fixedVolume", "movingVolume" })
  {
    SCOPED_TRACE(input);
    Case c(*module);
    ImageType::Pointer image = ReadImage(c.commandLine.Get(input));
    image->GetBufferPointer()[17] = std::numeric_limits<float>::quiet_NaN();
    uraft::WriteImage(image, c.In("nan.mha"));
    c.commandLine.Set(input, c.In("nan.mha").string());
    // Rejected, or ignored so that the field and the warped image stay finite.
    EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
  }
}

TEST(URAFTRegistrationBadInput, ConstantImages)
{
  REQUIRE_MODULE("URAFTRegistration");
  for (const char * method : { "demons", "symmetricDemons", "diffeomorphicDemons" })
  {
    SCOPED_TRACE(method);
    Case c(*module);
    uraft::WriteImage(MakeImage(64, 48, 0.2, 0.0, 100.0f), c.In("fixed.mha"));
    uraft::WriteImage(MakeImage(64, 48, 0.2, 0.0, 100.0f), c.In("moving.mha"));
    c.commandLine.Set("fixedVolume", c.In("fixed.mha").string());
    c.commandLine.Set("movingVolume", c.In("moving.mha").string());
    c.commandLine.Set("registrationMethod", method);
    EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
  }
}

TEST(URAFTRegistrationBadInput, TinyImages)
{
  REQUIRE_MODULE("URAFTRegistration");
  for (const unsigned side : { 8u, 3u, 1u })
  {
    for (const char * method : { "demons", "diffeomorphicDemons" })
    {
      SCOPED_TRACE(std::to_string(side) + " px, " + method);
      Case c(*module);
      uraft::WriteImage(MakeImage(side, side, 0.2, 0.0, std::nullopt, 1), c.In("fixed.mha"));
      uraft::WriteImage(MakeImage(side, side, 0.2, 0.0, std::nullopt, 2), c.In("moving.mha"));
      c.commandLine.Set("fixedVolume", c.In("fixed.mha").string());
      c.commandLine.Set("movingVolume", c.In("moving.mha").string());
      c.commandLine.Set("registrationMethod", method);
      EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
    }
  }
}

TEST(URAFTRegistrationBadInput, FixedAndMovingOnDifferentGrids)
{
  REQUIRE_MODULE("URAFTRegistration");
  // The moving frame at another spacing, size and origin: resampled onto the fixed grid, so the run succeeds
  // and its field lies on the fixed grid (checked by SucceedsAsAHostExpects through the reference).
  Case c(*module);
  uraft::WriteImage(MakeImage(50, 40, 0.31, 1.5, std::nullopt, 3), c.In("moving.nrrd"));
  c.commandLine.Set("movingVolume", c.In("moving.nrrd").string());
  EXPECT_TRUE(SucceedsAsAHostExpects(*module, c.commandLine, c.Run(), c.folder));
}

TEST(URAFTRegistrationBadInput, FixedAndMovingWithoutOverlap)
{
  REQUIRE_MODULE("URAFTRegistration");
  Case c(*module);
  uraft::WriteImage(MakeImage(64, 48, 0.2, 0.0, std::nullopt, 1), c.In("fixed.mha"));
  uraft::WriteImage(MakeImage(64, 48, 0.2, 500.0, std::nullopt, 2), c.In("moving.mha"));
  c.commandLine.Set("fixedVolume", c.In("fixed.mha").string());
  c.commandLine.Set("movingVolume", c.In("moving.mha").string());
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(URAFTRegistrationBadInput, UnwritableWarpedImageLeavesNoField)
{
  REQUIRE_MODULE("URAFTRegistration");
  // The good output must not be written when another one is unwritable.
  Case c(*module);
  c.commandLine.Set("outputVolume", (c.folder.Out() / "no-such-folder" / "warped.mha").string());
  const ProcessResult result = c.Run();
  EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 1));
}

// ---- URAFTTrain

TEST(URAFTTrainBadInput, OneFrameSequence)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  WriteSequence(MakeSequence(1, 80, 72), c.In("one-frame.igs.mha"));
  c.commandLine.Set("trainingSequences", c.In("one-frame.igs.mha").string());
  c.commandLine.Set("simulatedFraction", "0.5");
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

TEST(URAFTTrainBadInput, VideoThatIsNotAVideo)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  WriteText(c.In("clip.mp4"), "not a video\n");
  c.commandLine.Set("trainingSequences", c.In("clip.mp4").string());
  const ProcessResult result = c.Run();
  EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 1));
  EXPECT_NE(result.err.find("clip.mp4"), std::string::npos) << result.err;
}

TEST(URAFTTrainBadInput, NaNPixels)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  ImageSequence sequence = MakeSequence(4, 80, 72);
  for (auto & frame : sequence.frames)
  {
    frame->GetBufferPointer()[100] = std::numeric_limits<float>::quiet_NaN();
  }
  WriteSequence(sequence, c.In("nan.igs.mha"));
  c.commandLine.Set("trainingSequences", c.In("nan.igs.mha").string());
  c.commandLine.Set("simulatedFraction", "0");
  // Rejected, or ignored so that training stays finite.
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(URAFTTrainBadInput, ConstantSequence)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  WriteSequence(MakeSequence(4, 80, 72, 50.0f), c.In("constant.igs.mha"));
  c.commandLine.Set("trainingSequences", c.In("constant.igs.mha").string());
  c.commandLine.Set("simulatedFraction", "0");
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(URAFTTrainBadInput, SmallestWarpLargerThanTheLargest)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  c.commandLine.Set("warpPairAmplitude", "4");
  c.commandLine.Set("warpPairMinimumAmplitude", "6");
  const ProcessResult result = c.Run();
  EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 2));
  EXPECT_NE(result.err.find("--warpPairMinimumAmplitude"), std::string::npos) << result.err;
}

TEST(URAFTTrainBadInput, FramesSmallerThanTheCrop)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  WriteSequence(MakeSequence(4, 8, 8), c.In("tiny.igs.mha"));
  c.commandLine.Set("trainingSequences", c.In("tiny.igs.mha").string());
  c.commandLine.Set("simulatedFraction", "0");
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(URAFTTrainBadInput, CropSizeNotAMultipleOfEight)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  c.commandLine.Set("cropSize", "68");
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 2));
}

TEST(URAFTTrainBadInput, ResumeWithoutCheckpointFolder)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  c.commandLine.Unset("checkpointDirectory");
  c.commandLine.Set("resume", "true");
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 2));
}

TEST(URAFTTrainBadInput, UnwritableModelFailsBeforeALongTraining)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  c.commandLine.Set("steps", "1000000");
  c.commandLine.Set("outputModel", (c.folder.Out() / "no-such-folder" / "model.pt").string());
  const ProcessResult result = c.Run(120.0);
  EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 1));
  EXPECT_LT(result.seconds, 30.0);
}

TEST(URAFTTrainBadInput, CheckpointFolderIsAFile)
{
  REQUIRE_MODULE("URAFTTrain");
  Case c(*module);
  WriteText(c.In("not-a-folder"), "x\n");
  c.commandLine.Set("checkpointDirectory", c.In("not-a-folder").string());
  c.commandLine.Set("steps", "1000000");
  const ProcessResult result = c.Run(120.0);
  EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 1));
  EXPECT_LT(result.seconds, 30.0);
}

// ---- SimulateRespiratoryUltrasound

TEST(SimulateRespiratoryUltrasoundBadInput, NoOutputRequested)
{
  REQUIRE_MODULE("SimulateRespiratoryUltrasound");
  Case c(*module);
  c.commandLine.Unset("outputSequence");
  c.commandLine.Unset("outputDisplacementFieldSequence");
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 2));
}

TEST(SimulateRespiratoryUltrasoundBadInput, NonPositiveFrameRate)
{
  REQUIRE_MODULE("SimulateRespiratoryUltrasound");
  for (const char * rate : { "0", "-8" })
  {
    SCOPED_TRACE(rate);
    Case c(*module);
    c.commandLine.Set("frameRate", rate);
    EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 2));
  }
}

TEST(SimulateRespiratoryUltrasoundBadInput, SizeWithOneValueOrTooSmall)
{
  REQUIRE_MODULE("SimulateRespiratoryUltrasound");
  for (const char * size : { "64", "64,48,2", "1,1", "64,x", "-64,48" })
  {
    SCOPED_TRACE(size);
    Case c(*module);
    c.commandLine.Set("size", size);
    EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 2));
  }
}

TEST(SimulateRespiratoryUltrasoundBadInput, UnsupportedOutputFormat)
{
  REQUIRE_MODULE("SimulateRespiratoryUltrasound");
  Case c(*module);
  c.commandLine.Set("outputSequence", (c.folder.Out() / "sequence.xyz").string());
  const ProcessResult result = c.Run();
  EXPECT_TRUE(FailsCleanly(*module, result, c.folder, 2)); // refused from the description, before any work
  EXPECT_EQ(ParseProgress(result.out).starts, 0) << "work started before the outputs were checked";
}

TEST(SimulateRespiratoryUltrasoundBadInput, TinyImages)
{
  REQUIRE_MODULE("SimulateRespiratoryUltrasound");
  Case c(*module);
  c.commandLine.Set("size", "2,2");
  c.commandLine.Set("numberOfFrames", "2");
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

// ---- RespiratoryMotionCompensation (skipped until the module is built)

TEST(RespiratoryMotionCompensationBadInput, OneFrameSequence)
{
  REQUIRE_MODULE("RespiratoryMotionCompensation");
  Case c(*module);
  const std::string input = SequenceInput(*module);
  ASSERT_FALSE(input.empty()) << "no sequence input";
  WriteSequence(MakeSequence(1, 80, 72), c.In("one-frame.igs.mha"), true);
  c.commandLine.Set(input, c.In("one-frame.igs.mha").string());
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

TEST(RespiratoryMotionCompensationBadInput, NonPositiveFrameRateInTheFile)
{
  REQUIRE_MODULE("RespiratoryMotionCompensation");
  Case c(*module);
  const std::string input = SequenceInput(*module);
  ASSERT_FALSE(input.empty()) << "no sequence input";
  // Every frame at the same time: no frame rate can be derived.
  WriteSequence(MakeSequence(8, 80, 72, std::nullopt, 0.0), c.In("no-timing.igs.mha"), true);
  c.commandLine.Set(input, c.In("no-timing.igs.mha").string());
  if (const std::string rate = ParameterNamed(*module, "framerate"); !rate.empty())
  {
    c.commandLine.Unset(rate);
    if (const auto * p = module->description.Find(rate); p && p->defaultValue)
    {
      c.commandLine.Set(rate, *p->defaultValue);
    }
  }
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

TEST(RespiratoryMotionCompensationBadInput, NonPositiveFrameRateFlag)
{
  REQUIRE_MODULE("RespiratoryMotionCompensation");
  const std::string rate = ParameterNamed(*module, "framerate");
  if (rate.empty())
  {
    GTEST_SKIP() << "no frame-rate parameter";
  }
  for (const char * value : { "0", "-5" })
  {
    SCOPED_TRACE(value);
    Case c(*module);
    c.commandLine.Set(rate, value);
    EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 2)); // a usage error
  }
}

TEST(RespiratoryMotionCompensationBadInput, NaNPixels)
{
  REQUIRE_MODULE("RespiratoryMotionCompensation");
  Case c(*module);
  const std::string input = SequenceInput(*module);
  ASSERT_FALSE(input.empty()) << "no sequence input";
  ImageSequence sequence = ReadSequence(c.commandLine.Get(input));
  sequence.frames[1]->GetBufferPointer()[10] = std::numeric_limits<float>::quiet_NaN();
  WriteSequence(sequence, c.In("nan.igs.mha"));
  c.commandLine.Set(input, c.In("nan.igs.mha").string());
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(RespiratoryMotionCompensationBadInput, ConstantSequence)
{
  REQUIRE_MODULE("RespiratoryMotionCompensation");
  Case c(*module);
  const std::string input = SequenceInput(*module);
  ASSERT_FALSE(input.empty()) << "no sequence input";
  WriteSequence(MakeSequence(16, 80, 72, 80.0f), c.In("constant.igs.mha"), true);
  c.commandLine.Set(input, c.In("constant.igs.mha").string());
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(RespiratoryMotionCompensationBadInput, TinyFrames)
{
  REQUIRE_MODULE("RespiratoryMotionCompensation");
  Case c(*module);
  const std::string input = SequenceInput(*module);
  ASSERT_FALSE(input.empty()) << "no sequence input";
  WriteSequence(MakeSequence(16, 8, 8), c.In("tiny.igs.mha"), true);
  c.commandLine.Set(input, c.In("tiny.igs.mha").string());
  EXPECT_TRUE(SucceedsOrFailsCleanly(*module, c.commandLine, c.Run(), c.folder));
}

TEST(RespiratoryMotionCompensationBadInput, VideoThatIsNotAVideo)
{
  REQUIRE_MODULE("RespiratoryMotionCompensation");
  Case c(*module);
  const std::string input = SequenceInput(*module);
  ASSERT_FALSE(input.empty()) << "no sequence input";
  WriteText(c.In("clip.avi"), "not a video\n");
  c.commandLine.Set(input, c.In("clip.avi").string());
  EXPECT_TRUE(FailsCleanly(*module, c.Run(), c.folder, 1));
}

} // namespace
