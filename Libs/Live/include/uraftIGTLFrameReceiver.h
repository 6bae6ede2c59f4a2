#ifndef uraftIGTLFrameReceiver_h
#define uraftIGTLFrameReceiver_h

#include "uraftIGTLMessages.h"

#include <igtlClientSocket.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace uraft::live
{

/** Receives the IMAGE messages of one OpenIGTLink server (a PLUS server, URAFTReplayServer) on a thread of its own
 *  and keeps the newest Settings::bufferedFrames frames: a consumer slower than the stream takes them oldest first,
 *  and a frame pushed out of the buffer before it was taken is counted as dropped, so no queue grows. One buffered
 *  frame (the default) gives the lowest latency; more absorb a consumer's short stalls, each at most one frame
 *  interval of latency more. Messages of other types or devices are skipped; malformed ones (a CRC mismatch, a body
 *  shorter than its pixels, more than maximumFramePixels) are skipped and reported. */
class FrameReceiver
{
public:
  struct Settings
  {
    std::string host = "127.0.0.1";
    int port = 18944;
    std::string device;                      ///< IMAGE messages of this device only; empty: any
    std::size_t maximumFramePixels = 4096 * 4096;
    std::size_t bufferedFrames = 1; ///< at least 1
  };

  /** Connects; throws std::runtime_error when the server cannot be reached, std::invalid_argument for no buffered
   *  frame. */
  explicit FrameReceiver(const Settings & settings);
  ~FrameReceiver();
  FrameReceiver(const FrameReceiver &) = delete;
  FrameReceiver & operator=(const FrameReceiver &) = delete;

  /** The oldest buffered frame, waiting up to `timeout` for one; none when none came or the stream ended. */
  std::optional<ReceivedFrame> TakeNext(std::chrono::milliseconds timeout);
  /** Whether the server closed the connection (frames not taken yet can still be taken). */
  bool Ended() const;

  std::size_t FramesReceived() const;
  std::size_t FramesDropped() const;
  std::size_t MessagesRejected() const;
  /** What happened since the last call (rejected messages, the end of the stream), one line each. */
  std::vector<std::string> TakeEvents();

private:
  void Receive();

  Settings m_Settings;
  igtl::ClientSocket::Pointer m_Socket;
  int m_Descriptor = -1;
  mutable std::mutex m_Lock;
  std::condition_variable m_Arrived;
  std::deque<ReceivedFrame> m_Buffered;
  std::size_t m_Received = 0;
  std::size_t m_Dropped = 0;
  std::size_t m_Rejected = 0;
  bool m_Ended = false;
  std::vector<std::string> m_Events;
  std::thread m_Thread;
};

} // namespace uraft::live

#endif
