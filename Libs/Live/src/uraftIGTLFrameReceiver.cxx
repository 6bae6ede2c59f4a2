#include "uraftIGTLFrameReceiver.h"

#include <igtlClientSocket.h>
#include <igtlMessageHeader.h>
#include <igtl_image.h>

#include <sys/socket.h>

#include <cstring>
#include <stdexcept>
#include <vector>

namespace uraft::live
{
namespace
{

/** igtl::ClientSocket with its descriptor, so that the receiving thread can be woken by shutdown(2). */
class InterruptibleSocket : public igtl::ClientSocket
{
public:
  using Self = InterruptibleSocket;
  using Superclass = igtl::ClientSocket;
  using Pointer = igtl::SmartPointer<Self>;
  igtlTypeMacro(InterruptibleSocket, igtl::ClientSocket)
  igtlNewMacro(InterruptibleSocket)
  int Descriptor() const { return m_SocketDescriptor; }

protected:
  InterruptibleSocket() = default;
  ~InterruptibleSocket() override = default;
};

/** An IMAGE body as large as `pixels` float64 pixels of 4 components and its image header. */
int64_t LargestImageBody(std::size_t pixels)
{
  return IGTL_IMAGE_HEADER_SIZE + static_cast<int64_t>(pixels) * 8 * 4;
}

} // namespace

FrameReceiver::FrameReceiver(const Settings & settings)
  : m_Settings(settings)
{
  if (settings.bufferedFrames == 0)
  {
    throw std::invalid_argument("the frame receiver needs at least one buffered frame");
  }
  igtl::Object::GlobalWarningDisplayOff(); // the library's multi-line messages: the error below says it in one
  auto socket = InterruptibleSocket::New();
  if (socket->ConnectToServer(settings.host.c_str(), settings.port) != 0)
  {
    throw std::runtime_error("cannot connect to the OpenIGTLink server " + settings.host + ":" +
                             std::to_string(settings.port));
  }
  m_Descriptor = socket->Descriptor();
  m_Socket = socket.GetPointer();
  m_Thread = std::thread([this] { Receive(); });
}

FrameReceiver::~FrameReceiver()
{
  if (m_Descriptor >= 0)
  {
    ::shutdown(m_Descriptor, SHUT_RDWR); // wakes the receiving thread's recv
  }
  if (m_Thread.joinable())
  {
    m_Thread.join();
  }
  m_Socket->CloseSocket();
}

void
FrameReceiver::Receive()
{
  const int64_t largestBody = LargestImageBody(m_Settings.maximumFramePixels);
  while (true)
  {
    auto header = igtl::MessageHeader::New();
    header->InitPack();
    if (m_Socket->Receive(header->GetPackPointer(), header->GetPackSize()) != header->GetPackSize())
    {
      break; // closed by the server (or by the destructor)
    }
    header->Unpack();
    const bool image = std::strcmp(header->GetDeviceType(), "IMAGE") == 0;
    const bool wanted = m_Settings.device.empty() || m_Settings.device == header->GetDeviceName();
    const int64_t bodySize = header->GetBodySizeToRead();
    if (!image || !wanted || bodySize < IGTL_IMAGE_HEADER_SIZE || bodySize > largestBody)
    {
      if (image && wanted)
      {
        const std::lock_guard<std::mutex> lock(m_Lock);
        ++m_Rejected;
        m_Events.push_back("skipped an IMAGE message of " + std::to_string(bodySize) + " bytes (" +
                           (bodySize > largestBody ? "more than --maximumFramePixels allow" : "no image header") +
                           ")");
      }
      if (bodySize > 0 && m_Socket->Skip(static_cast<int>(bodySize), 1) == 0)
      {
        break;
      }
      continue;
    }
    auto message = igtl::ImageMessage::New();
    message->SetMessageHeader(header);
    message->AllocatePack();
    if (m_Socket->Receive(message->GetPackBodyPointer(), message->GetPackBodySize()) != message->GetPackBodySize())
    {
      break;
    }
    std::optional<ReceivedFrame> frame;
    std::string problem;
    if (!(message->Unpack(1) & igtl::MessageHeader::UNPACK_BODY))
    {
      problem = "a CRC mismatch";
    }
    else
    {
      int dimensions[3];
      message->GetDimensions(dimensions);
      if (static_cast<int64_t>(dimensions[0]) * dimensions[1] > static_cast<int64_t>(m_Settings.maximumFramePixels))
      {
        problem = std::to_string(dimensions[0]) + " x " + std::to_string(dimensions[1]) +
                  " pixels, more than --maximumFramePixels";
      }
      else
      {
        try
        {
          frame = ToReceivedFrame(message);
          frame->arrival = std::chrono::steady_clock::now();
        }
        catch (const std::exception & error)
        {
          problem = error.what();
        }
      }
    }
    const std::lock_guard<std::mutex> lock(m_Lock);
    if (!frame)
    {
      ++m_Rejected;
      m_Events.push_back("skipped an IMAGE message: " + problem);
      continue;
    }
    ++m_Received;
    m_Buffered.push_back(std::move(*frame));
    if (m_Buffered.size() > m_Settings.bufferedFrames)
    {
      m_Buffered.pop_front(); // the consumer never took it
      ++m_Dropped;
    }
    m_Arrived.notify_one();
  }
  const std::lock_guard<std::mutex> lock(m_Lock);
  m_Ended = true;
  m_Events.push_back("the input server closed the connection");
  m_Arrived.notify_all();
}

std::optional<ReceivedFrame>
FrameReceiver::TakeNext(std::chrono::milliseconds timeout)
{
  std::unique_lock<std::mutex> lock(m_Lock);
  m_Arrived.wait_for(lock, timeout, [this] { return !m_Buffered.empty() || m_Ended; });
  if (m_Buffered.empty())
  {
    return std::nullopt;
  }
  ReceivedFrame frame = std::move(m_Buffered.front());
  m_Buffered.pop_front();
  return frame;
}

bool
FrameReceiver::Ended() const
{
  const std::lock_guard<std::mutex> lock(m_Lock);
  return m_Ended;
}

std::size_t
FrameReceiver::FramesReceived() const
{
  const std::lock_guard<std::mutex> lock(m_Lock);
  return m_Received;
}

std::size_t
FrameReceiver::FramesDropped() const
{
  const std::lock_guard<std::mutex> lock(m_Lock);
  return m_Dropped;
}

std::size_t
FrameReceiver::MessagesRejected() const
{
  const std::lock_guard<std::mutex> lock(m_Lock);
  return m_Rejected;
}

std::vector<std::string>
FrameReceiver::TakeEvents()
{
  const std::lock_guard<std::mutex> lock(m_Lock);
  std::vector<std::string> events;
  events.swap(m_Events);
  return events;
}

} // namespace uraft::live
