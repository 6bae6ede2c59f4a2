#include "uraftIGTLResultServer.h"

#include <csignal>
#include <stdexcept>
#include <string>

namespace uraft::live
{

ResultServer::ResultServer(int port)
  : m_Server(ListeningSocket::New())
{
  std::signal(SIGPIPE, SIG_IGN); // a consumer's closed socket gives EPIPE instead
  if (m_Server->Listen(port) != 0)
  {
    throw std::runtime_error("cannot serve on port " + std::to_string(port) + " (in use?)");
  }
  m_Port = m_Server->GetServerPort();
  m_Thread = std::thread([this] { Accept(); });
}

ResultServer::~ResultServer()
{
  m_Stopping = true;
  if (m_Thread.joinable())
  {
    m_Thread.join();
  }
  const std::lock_guard<std::mutex> lock(m_Lock);
  for (auto & consumer : m_Consumers)
  {
    consumer->CloseSocket();
  }
  m_Server->CloseSocket();
}

void
ResultServer::Accept()
{
  while (!m_Stopping)
  {
    igtl::ClientSocket::Pointer consumer = m_Server->WaitForConnection(100);
    if (consumer.IsNotNull())
    {
      consumer->SetSendTimeout(500); // a consumer that stops reading is dropped, not waited for
      const std::lock_guard<std::mutex> lock(m_Lock);
      m_Consumers.push_back(consumer);
    }
  }
}

void
ResultServer::Broadcast(const std::vector<igtl::MessageBase::Pointer> & messages)
{
  for (const auto & message : messages)
  {
    message->Pack();
  }
  const std::lock_guard<std::mutex> lock(m_Lock);
  for (auto consumer = m_Consumers.begin(); consumer != m_Consumers.end();)
  {
    bool sent = true;
    for (const auto & message : messages)
    {
      if ((*consumer)->Send(message->GetPackPointer(), static_cast<int>(message->GetPackSize())) == 0)
      {
        sent = false;
        break;
      }
    }
    if (sent)
    {
      ++consumer;
    }
    else
    {
      (*consumer)->CloseSocket();
      consumer = m_Consumers.erase(consumer);
    }
  }
}

std::size_t
ResultServer::Consumers() const
{
  const std::lock_guard<std::mutex> lock(m_Lock);
  return m_Consumers.size();
}

} // namespace uraft::live
