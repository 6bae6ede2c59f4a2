// The live module and the replay server as processes on loopback (127.0.0.1): a replayed simulated sequence is
// compensated live, and what the module records and serves is checked against the offline module's.

#include "uraftIGTLMessages.h"
#include "uraftImageIO.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSequenceIO.h"

#include <igtlClientSocket.h>
#include <igtlMessageHeader.h>
#include <igtlServerSocket.h>
#include <igtlStringMessage.h>
#include <igtlTimeStamp.h>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

extern char ** environ;

namespace
{

using namespace uraft;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

/** A child process, killed when the test leaves it running. */
class Process
{
public:
  Process(const std::string & executable, std::vector<std::string> arguments, const fs::path & log)
  {
    arguments.insert(arguments.begin(), executable);
    std::vector<char *> argv;
    for (auto & argument : arguments)
    {
      argv.push_back(argument.data());
    }
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    EXPECT_EQ(posix_spawn(&m_Pid, executable.c_str(), &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Process()
  {
    if (m_Pid > 0)
    {
      ::kill(m_Pid, SIGKILL);
      Wait();
    }
  }
  void Kill() { ::kill(m_Pid, SIGKILL); }
  /** The exit code, -signal when a signal ended it. */
  int Wait()
  {
    int status = 0;
    ::waitpid(m_Pid, &status, 0);
    m_Pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }

private:
  pid_t m_Pid = -1;
};

/** A port nothing listens on now. */
int FreePort()
{
  auto server = igtl::ServerSocket::New();
  EXPECT_EQ(server->CreateServer(0), 0);
  const int port = server->GetServerPort();
  server->CloseSocket();
  return port;
}

std::map<std::string, double> ReturnValues(const fs::path & file)
{
  std::map<std::string, double> values;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
  {
    const auto equals = line.find(" = ");
    if (equals != std::string::npos)
    {
      values[line.substr(0, equals)] = std::stod(line.substr(equals + 3));
    }
  }
  return values;
}

std::string Text(const fs::path & file)
{
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class LiveCLI : public ::testing::Test
{
protected:
  void SetUp() override
  {
    igtl::Object::GlobalWarningDisplayOff(); // the consumer's connection attempts before the module listens
    m_Folder = fs::temp_directory_path() / ("uraft-live-" + std::to_string(::getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(m_Folder);
    fs::create_directories(m_Folder);
  }
  void TearDown() override { fs::remove_all(m_Folder); }

  /** A simulated breathing lung of `frames` frames of `size` pixels, written as a PLUS sequence. OpenIGTLink carries
   *  the geometry in float32: 0.5 mm pixels and a zero origin make the frames' grid exact on the way, so that the
   *  live fields can equal the offline ones (a grid off by 1e-7 mm changes some of DIS's patch choices). */
  fs::path Sequence(unsigned frames, unsigned size, double frameRate)
  {
    RespiratorySimulationParameters p;
    p.width = size;
    p.height = size;
    p.spacing = 0.5;
    p.numberOfFrames = frames;
    p.frameRate = frameRate;
    p.respirationRate = 15.0;
    p.amplitude = 3.0;
    p.seed = 11;
    const auto path = m_Folder / "input.igs.mha";
    WriteSequence(SimulateRespiratoryUltrasound(p).sequence, path);
    return path;
  }

  /** The live module against a replay server of `sequence` at `frameRate`, until `frames` are processed. */
  int RunLive(const fs::path & sequence, double frameRate, unsigned frames, const std::vector<std::string> & extra = {})
  {
    const int input = FreePort();
    Process replay(REPLAY_EXECUTABLE,
                   { "--inputSequence", sequence.string(), "--port", std::to_string(input), "--frameRate",
                     std::to_string(frameRate), "--waitSeconds", "60" },
                   m_Folder / "replay.log");
    std::this_thread::sleep_for(300ms); // the replay server listens before the module connects
    std::vector<std::string> arguments{ "--inputServer", "127.0.0.1:" + std::to_string(input), "--outputPort",
                                        std::to_string(FreePort()), "--maximumFrames", std::to_string(frames),
                                        "--threads", "1", "--outputDisplacementFieldSequence",
                                        (m_Folder / "live-fields.mha").string(), "--outputSequence",
                                        (m_Folder / "live.igs.mha").string(), "--returnparameterfile",
                                        (m_Folder / "live.txt").string() };
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    Process live(LIVE_EXECUTABLE, arguments, m_Folder / "live.log");
    return live.Wait();
  }

  fs::path m_Folder;
};

} // namespace

TEST_F(LiveCLI, EveryReplayedFrameIsProcessedInOrderAsTheOfflineModuleDoes)
{
  // 240 frames at 30 frames/s, all buffered: a stall of the machine delays frames but drops none.
  const fs::path sequence = Sequence(240, 64, 30.0);
  ASSERT_EQ(RunLive(sequence, 30.0, 240, { "--bufferedFrames", "240" }), 0) << Text(m_Folder / "live.log");
  const auto values = ReturnValues(m_Folder / "live.txt");
  EXPECT_EQ(values.at("framesReceived"), 240);
  EXPECT_EQ(values.at("framesProcessed"), 240);
  EXPECT_EQ(values.at("framesDropped"), 0);
  EXPECT_GT(values.at("latencyP50"), 0.0);

  // The same frames through the offline module, one run from the first frame, as the live module registers them.
  const std::string offline = std::string(OFFLINE_EXECUTABLE) + " --inputSequence " + sequence.string() +
                              " --skipResidual --parallelFrames 1 --threads 1 --outputDisplacementFieldSequence " +
                              (m_Folder / "offline-fields.mha").string() + " > " + (m_Folder / "offline.log").string();
  ASSERT_EQ(std::system(offline.c_str()), 0) << Text(m_Folder / "offline.log");
  const auto live = ReadDisplacementFieldSequence(m_Folder / "live-fields.mha");
  const auto reference = ReadDisplacementFieldSequence(m_Folder / "offline-fields.mha");
  ASSERT_EQ(live.fields.size(), reference.fields.size());
  double largest = 0.0;
  for (std::size_t i = 0; i < live.fields.size(); ++i)
  {
    const std::size_t pixels = live.fields[i]->GetLargestPossibleRegion().GetNumberOfPixels();
    ASSERT_EQ(pixels, reference.fields[i]->GetLargestPossibleRegion().GetNumberOfPixels());
    for (std::size_t k = 0; k < pixels; ++k)
    {
      for (unsigned int d = 0; d < 2; ++d)
      {
        largest = std::max<double>(largest, std::abs(live.fields[i]->GetBufferPointer()[k][d] -
                                                     reference.fields[i]->GetBufferPointer()[k][d]));
      }
    }
  }
  EXPECT_LE(largest, 1e-4) << "mm";

  // The recording keeps the input's time stamps.
  const ImageSequence recorded = ReadSequence(m_Folder / "live.igs.mha");
  const ImageSequence input = ReadSequence(sequence);
  ASSERT_EQ(recorded.frames.size(), 240u);
  for (std::size_t i = 0; i < 240; ++i)
  {
    EXPECT_NEAR(recorded.timestamps[i], input.timestamps[i], 1e-6);
  }
}

TEST_F(LiveCLI, AFasterStreamDropsFramesAndCountsThem)
{
  const fs::path sequence = Sequence(60, 256, 200.0);
  ASSERT_EQ(RunLive(sequence, 200.0, 0), 0) << Text(m_Folder / "live.log");
  const auto values = ReturnValues(m_Folder / "live.txt");
  EXPECT_EQ(values.at("framesReceived"), 60);
  EXPECT_GT(values.at("framesDropped"), 0);
  EXPECT_LT(values.at("framesProcessed"), 60);
  // Processed, dropped, and at most the last one untaken when the stream ended.
  EXPECT_GE(values.at("framesProcessed") + values.at("framesDropped"), 59);
  EXPECT_LT(values.at("latencyP99"), 2000.0) << "a frame waited for more than its successor";
}

TEST_F(LiveCLI, ConsumersGetEveryResultStampedWithItsFrame)
{
  const fs::path sequence = Sequence(20, 64, 10.0);
  const int input = FreePort();
  const int output = FreePort();
  Process replay(REPLAY_EXECUTABLE,
                 { "--inputSequence", sequence.string(), "--port", std::to_string(input), "--frameRate", "10",
                   "--loop", "--waitSeconds", "60" },
                 m_Folder / "replay.log");
  std::this_thread::sleep_for(300ms);
  Process live(LIVE_EXECUTABLE,
               { "--inputServer", "127.0.0.1:" + std::to_string(input), "--outputPort", std::to_string(output),
                 "--threads", "1" },
               m_Folder / "live.log");
  auto consumer = igtl::ClientSocket::New();
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (consumer->ConnectToServer("127.0.0.1", output) != 0 && std::chrono::steady_clock::now() < deadline)
  {
    std::this_thread::sleep_for(100ms);
  }
  std::map<std::string, std::set<double>> stamps; // device: time stamps
  std::string respiration;
  while (stamps["Respiration"].size() < 5 && std::chrono::steady_clock::now() < deadline)
  {
    auto header = igtl::MessageHeader::New();
    header->InitPack();
    ASSERT_EQ(consumer->Receive(header->GetPackPointer(), header->GetPackSize()), header->GetPackSize());
    header->Unpack();
    auto stamp = igtl::TimeStamp::New();
    header->GetTimeStamp(stamp);
    stamps[header->GetDeviceName()].insert(stamp->GetTimeStamp());
    if (std::string(header->GetDeviceType()) == "STRING")
    {
      auto text = igtl::StringMessage::New();
      text->SetMessageHeader(header);
      text->AllocatePack();
      consumer->Receive(text->GetPackBodyPointer(), text->GetPackBodySize());
      text->Unpack(1);
      respiration = text->GetString();
    }
    else
    {
      consumer->Skip(header->GetBodySizeToRead(), 1);
    }
  }
  consumer->CloseSocket();
  ASSERT_GE(stamps["Respiration"].size(), 5u);
  for (const char * device : { "Compensated", "Displacement", "TrackedPoint" })
  {
    // Every frame's four messages carry its time stamp (the last frame's may still be on its way).
    std::set<double> missing;
    for (const double time : stamps["Respiration"])
    {
      if (!stamps[device].count(time))
      {
        missing.insert(time);
      }
    }
    EXPECT_LE(missing.size(), 0u) << device;
  }
  EXPECT_EQ(respiration.rfind("rate=", 0), 0u) << respiration;
  EXPECT_NE(respiration.find(";phase="), std::string::npos) << respiration;
  EXPECT_NE(respiration.find(";confidence="), std::string::npos) << respiration;
}

TEST_F(LiveCLI, AVanishingInputKeepsTheRecordingMadeSoFar)
{
  const fs::path sequence = Sequence(200, 64, 20.0);
  const int input = FreePort();
  Process replay(REPLAY_EXECUTABLE,
                 { "--inputSequence", sequence.string(), "--port", std::to_string(input), "--waitSeconds", "60" },
                 m_Folder / "replay.log");
  std::this_thread::sleep_for(300ms);
  Process live(LIVE_EXECUTABLE,
               { "--inputServer", "127.0.0.1:" + std::to_string(input), "--outputPort", std::to_string(FreePort()),
                 "--threads", "1", "--outputSequence", (m_Folder / "live.igs.mha").string(), "--returnparameterfile",
                 (m_Folder / "live.txt").string() },
               m_Folder / "live.log");
  std::this_thread::sleep_for(2s);
  replay.Kill(); // mid-stream
  ASSERT_EQ(live.Wait(), 0) << Text(m_Folder / "live.log");
  EXPECT_NE(Text(m_Folder / "live.log").find("the input server closed the connection"), std::string::npos);
  const auto values = ReturnValues(m_Folder / "live.txt");
  EXPECT_GT(values.at("framesProcessed"), 5);
  EXPECT_LT(values.at("framesProcessed"), 200);
  EXPECT_EQ(ReadSequence(m_Folder / "live.igs.mha").frames.size(), static_cast<std::size_t>(values.at("framesProcessed")));
}

TEST_F(LiveCLI, WithReconnectTheModuleFollowsARestartedServer)
{
  const fs::path sequence = Sequence(20, 64, 20.0);
  const int input = FreePort();
  const auto replayArguments = std::vector<std::string>{ "--inputSequence", sequence.string(), "--port",
                                                         std::to_string(input), "--waitSeconds", "60" };
  auto first = std::make_unique<Process>(REPLAY_EXECUTABLE, replayArguments, m_Folder / "replay1.log");
  std::this_thread::sleep_for(300ms);
  Process live(LIVE_EXECUTABLE,
               { "--inputServer", "127.0.0.1:" + std::to_string(input), "--outputPort", std::to_string(FreePort()),
                 "--threads", "1", "--reconnect", "--maximumFrames", "30", "--returnparameterfile",
                 (m_Folder / "live.txt").string() },
               m_Folder / "live.log");
  ASSERT_EQ(first->Wait(), 0) << Text(m_Folder / "replay1.log"); // sent its 20 frames and closed
  // The same port again at once, though its last connection is in TIME_WAIT.
  Process second(REPLAY_EXECUTABLE, replayArguments, m_Folder / "replay2.log");
  ASSERT_EQ(live.Wait(), 0) << Text(m_Folder / "live.log");
  EXPECT_NE(Text(m_Folder / "live.log").find("connected to 127.0.0.1"), std::string::npos) << Text(m_Folder / "live.log");
  EXPECT_EQ(ReturnValues(m_Folder / "live.txt").at("framesProcessed"), 30);
  EXPECT_EQ(second.Wait(), 0) << Text(m_Folder / "replay2.log");
}

TEST_F(LiveCLI, AnUnreachableInputIsAOneLineErrorAndWritesNothing)
{
  Process live(LIVE_EXECUTABLE,
               { "--inputServer", "127.0.0.1:" + std::to_string(FreePort()), "--outputPort", std::to_string(FreePort()),
                 "--outputSequence", (m_Folder / "live.igs.mha").string() },
               m_Folder / "live.log");
  EXPECT_EQ(live.Wait(), 1);
  EXPECT_NE(Text(m_Folder / "live.log").find("cannot connect to the OpenIGTLink server"), std::string::npos)
    << Text(m_Folder / "live.log");
  EXPECT_FALSE(fs::exists(m_Folder / "live.igs.mha"));
  Process bad(LIVE_EXECUTABLE, { "--inputServer", "nowhere" }, m_Folder / "bad.log");
  EXPECT_EQ(bad.Wait(), 2);
}
