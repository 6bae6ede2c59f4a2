// Replays a recorded sequence as an OpenIGTLink server: waits for a client, then sends one IMAGE message a frame
// at the recorded rate.

#include "URAFTReplayServerXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftIGTLListeningSocket.h"
#include "uraftIGTLMessages.h"
#include "uraftSequenceIO.h"

#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

int main(int argc, char * argv[])
{
  using namespace uraft;
  return cli::RunModule(URAFTReplayServerXML, argc, argv, [](cli::Arguments & a) {
    const double frameRate = a.GetDouble("frameRate");
    const ImageSequence sequence = ReadSequence(a.GetString("inputSequence"), frameRate, 1);
    if (!(frameRate > 0.0) && !(sequence.FrameRate() > 0.0))
    {
      throw std::runtime_error("the sequence's time stamps give no frame rate; give --frameRate");
    }
    std::signal(SIGPIPE, SIG_IGN); // a client that leaves gives an error on the next send

    auto server = live::ListeningSocket::New();
    if (server->Listen(a.GetInt("port")) != 0)
    {
      throw std::runtime_error("cannot serve on port " + std::to_string(a.GetInt("port")) + " (in use?)");
    }
    std::cout << "serving " << sequence.frames.size() << " frames on port " << server->GetServerPort() << std::endl;
    const auto client =
      server->WaitForConnection(static_cast<unsigned long>(1000.0 * a.GetDouble("waitSeconds")));
    if (client.IsNull())
    {
      throw std::runtime_error("no client connected within --waitSeconds");
    }

    // Frame i leaves at its time stamp after the first (or at i / frameRate), loops one interval after the last.
    const double interval = frameRate > 0.0 ? 1.0 / frameRate : 1.0 / sequence.FrameRate();
    const double duration = sequence.timestamps.back() - sequence.timestamps.front() + interval;
    const auto start = std::chrono::steady_clock::now();
    std::size_t sent = 0;
    for (std::size_t round = 0; round == 0 || a.GetBool("loop"); ++round)
    {
      bool connected = true;
      for (std::size_t i = 0; i < sequence.frames.size() && connected; ++i)
      {
        const double time = static_cast<double>(round) * duration + sequence.timestamps[i];
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double>(time - sequence.timestamps.front())));
        connected = live::SendMessage(client, live::ToImageMessage(sequence.frames[i], a.GetString("device"), time));
        sent += connected ? 1 : 0;
      }
      if (!connected)
      {
        std::cout << "the client left after " << sent << " frames" << std::endl;
        break;
      }
    }
    client->CloseSocket();
    server->CloseSocket();
    a.SetReturnValue("framesSent", static_cast<double>(sent));
    return 0;
  });
}
