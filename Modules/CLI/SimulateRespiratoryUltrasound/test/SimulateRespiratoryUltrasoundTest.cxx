#include "uraftSequenceIO.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace
{

namespace fs = std::filesystem;

class SimulateRespiratoryUltrasoundTest : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_Folder = fs::temp_directory_path() / ("SimulateRespiratoryUltrasoundTest_" + std::string(info->name()));
    fs::remove_all(m_Folder);
    fs::create_directories(m_Folder);
  }
  void
  TearDown() override
  {
    std::error_code error;
    fs::remove_all(m_Folder, error);
  }

  /** Runs the module with `arguments`; returns its exit code, its stdout and stderr in `output`. */
  int
  Run(const std::string & arguments, std::string & output) const
  {
    const fs::path log = m_Folder / "log.txt";
    const std::string command =
      std::string("\"") + SIMULATE_RESPIRATORY_ULTRASOUND_EXECUTABLE + "\" " + arguments + " > \"" + log.string() + "\" 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream stream(log);
    std::stringstream text;
    text << stream.rdbuf();
    output = text.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path m_Folder;
};

TEST_F(SimulateRespiratoryUltrasoundTest, WritesSequenceAndGroundTruth)
{
  const fs::path sequencePath = m_Folder / "breathing.igs.mha";
  const fs::path fieldsPath = m_Folder / "truth.mha";
  const fs::path returnPath = m_Folder / "return.txt";
  std::string output;
  const int code = Run("--outputSequence \"" + sequencePath.string() + "\" --outputDisplacementFieldSequence \"" +
                         fieldsPath.string() + "\" --numberOfFrames 6 --frameRate 4 --respirationRate 20 " +
                         "--amplitude 2 --size 40,30 --spacing 0.3 --tissue liver --outOfPlane 0.2 --seed 3 " +
                         "--returnparameterfile \"" + returnPath.string() + "\"",
                       output);
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("True respiration rate: "), std::string::npos) << output;

  const auto sequence = uraft::ReadSequence(sequencePath);
  ASSERT_EQ(sequence.frames.size(), 6u);
  EXPECT_NEAR(sequence.FrameRate(), 4.0, 1e-6);
  const auto * frame = sequence.frames[5].GetPointer();
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[0], 40u);
  EXPECT_EQ(frame->GetLargestPossibleRegion().GetSize()[1], 30u);
  EXPECT_NEAR(frame->GetSpacing()[0], 0.3, 1e-9);
  EXPECT_NEAR(frame->GetSpacing()[1], 0.3, 1e-9);
  for (std::size_t i = 0; i < 40 * 30; ++i)
  {
    const float value = frame->GetBufferPointer()[i];
    ASSERT_GE(value, 0.0f);
    ASSERT_LE(value, 255.0f);
    ASSERT_EQ(value, std::round(value)); // 8-bit gray levels
  }
  std::ifstream header(sequencePath, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(header)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("ElementType = MET_UCHAR"), std::string::npos);
  EXPECT_NE(text.find("Seq_Frame0005_Timestamp = 1.25"), std::string::npos);

  const auto truth = uraft::ReadDisplacementFieldSequence(fieldsPath);
  ASSERT_EQ(truth.fields.size(), 6u);
  EXPECT_EQ(truth.timestamps, sequence.timestamps);
  EXPECT_EQ(truth.fields[0]->GetLargestPossibleRegion().GetSize(), frame->GetLargestPossibleRegion().GetSize());
  EXPECT_NEAR(truth.fields[0]->GetSpacing()[1], 0.3, 1e-9);
  double largest = 0.0;
  for (const auto & field : truth.fields)
  {
    for (std::size_t i = 0; i < 40 * 30; ++i)
    {
      largest = std::max(largest, static_cast<double>(field->GetBufferPointer()[i].GetNorm()));
    }
  }
  EXPECT_GT(largest, 0.2);
  EXPECT_LT(largest, 3.5);

  std::ifstream returned(returnPath);
  std::string line;
  std::getline(returned, line);
  EXPECT_EQ(line.rfind("trueRespirationRate = ", 0), 0u) << line;
  const double rate = std::stod(line.substr(line.find('=') + 1));
  EXPECT_GT(rate, 14.0);
  EXPECT_LT(rate, 26.0);
}

TEST_F(SimulateRespiratoryUltrasoundTest, RejectsAnUnknownTissue)
{
  const fs::path sequencePath = m_Folder / "never.mha";
  std::string output;
  EXPECT_EQ(Run("--outputSequence \"" + sequencePath.string() + "\" --tissue heart --numberOfFrames 2 --size 16,16",
                output),
            2)
    << output;
  EXPECT_NE(output.find("error"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(sequencePath));
}

TEST_F(SimulateRespiratoryUltrasoundTest, RejectsBadUsage)
{
  std::string output;
  EXPECT_EQ(Run("--numberOfFrames 2", output), 2) << output; // nothing to write
  EXPECT_EQ(Run("--outputSequence \"" + (m_Folder / "a.mha").string() + "\" --size 16", output), 2) << output;
  EXPECT_EQ(Run("--outputSequence \"" + (m_Folder / "a.mha").string() + "\" --numberOfFrames 0", output), 2)
    << output;
  EXPECT_EQ(Run("--help", output), 0);
  EXPECT_NE(output.find("--respirationRate"), std::string::npos) << output;
  EXPECT_EQ(Run("--xml", output), 0);
  EXPECT_NE(output.find("<category>Ultrasound.U-RAFT</category>"), std::string::npos);
}

} // namespace
