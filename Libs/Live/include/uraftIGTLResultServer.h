#ifndef uraftIGTLResultServer_h
#define uraftIGTLResultServer_h

#include "uraftIGTLListeningSocket.h"

#include <igtlClientSocket.h>
#include <igtlMessageBase.h>

#include <atomic>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace uraft::live
{

/** An OpenIGTLink server that sends every message it is given to each connected consumer (Slicer's OpenIGTLinkIF,
 *  a recorder). Consumers connect and leave at any time: one that is gone is dropped at its next message, and the
 *  others are still served. Ignores SIGPIPE for the process, so that a consumer closing mid-message cannot end it. */
class ResultServer
{
public:
  /** Listens on `port` (0: a free port, see Port()); throws std::runtime_error when it cannot. */
  explicit ResultServer(int port);
  ~ResultServer();
  ResultServer(const ResultServer &) = delete;
  ResultServer & operator=(const ResultServer &) = delete;

  int Port() const { return m_Port; }
  /** Sends the messages, packed, to every consumer, in order. */
  void Broadcast(const std::vector<igtl::MessageBase::Pointer> & messages);
  std::size_t Consumers() const;

private:
  void Accept();

  ListeningSocket::Pointer m_Server;
  int m_Port = 0;
  mutable std::mutex m_Lock;
  std::vector<igtl::ClientSocket::Pointer> m_Consumers;
  std::atomic<bool> m_Stopping{ false };
  std::thread m_Thread;
};

} // namespace uraft::live

#endif
