// The receiver and the result server over loopback sockets (127.0.0.1), against a test server that can send
// anything, malformed messages included.

#include "uraftIGTLFrameReceiver.h"
#include "uraftIGTLResultServer.h"

#include <igtlClientSocket.h>
#include <igtlMessageHeader.h>
#include <igtlServerSocket.h>
#include <igtlStatusMessage.h>
#include <igtl_header.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

using namespace uraft;
using namespace uraft::live;
using namespace std::chrono_literals;

namespace
{

ImageType::Pointer Frame(unsigned int size, float value)
{
  auto image = ImageType::New();
  image->SetRegions(ImageType::SizeType{ { size, size } });
  image->Allocate();
  image->FillBuffer(value);
  return image;
}

/** A server the receiver connects to, and the test's end of that connection. */
struct TestServer
{
  igtl::ServerSocket::Pointer server = igtl::ServerSocket::New();
  igtl::ClientSocket::Pointer connection;
  int port = 0;

  TestServer()
  {
    EXPECT_EQ(server->CreateServer(0), 0);
    port = server->GetServerPort();
  }
  void Accept()
  {
    connection = server->WaitForConnection(5000);
    ASSERT_TRUE(connection.IsNotNull());
  }
  void Send(igtl::MessageBase * message)
  {
    message->Pack();
    ASSERT_NE(connection->Send(message->GetPackPointer(), static_cast<int>(message->GetPackSize())), 0);
  }
  ~TestServer()
  {
    if (connection.IsNotNull())
    {
      connection->CloseSocket();
    }
    server->CloseSocket();
  }
};

FrameReceiver::Settings At(int port, std::size_t maximumPixels = 4096)
{
  FrameReceiver::Settings settings;
  settings.port = port;
  settings.maximumFramePixels = maximumPixels;
  return settings;
}

} // namespace

TEST(IGTLStreaming, TheReceiverKeepsTheNewestFrameAndCountsTheOthersDropped)
{
  TestServer server;
  FrameReceiver receiver(At(server.port));
  server.Accept();
  for (int i = 0; i < 10; ++i)
  {
    server.Send(ToImageMessage(Frame(16, static_cast<float>(i)), "Image", i));
  }
  auto status = igtl::StatusMessage::New(); // another type, skipped
  status->SetDeviceName("Image");
  server.Send(status);
  server.Send(ToImageMessage(Frame(16, 10.0f), "Image", 10.0));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (receiver.FramesReceived() < 11 && std::chrono::steady_clock::now() < deadline)
  {
    std::this_thread::sleep_for(10ms);
  }
  const auto frame = receiver.TakeNext(1s);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->image->GetBufferPointer()[0], 10.0f);
  EXPECT_EQ(receiver.FramesReceived(), 11u);
  EXPECT_EQ(receiver.FramesDropped(), 10u);
  EXPECT_FALSE(receiver.TakeNext(50ms)); // nothing newer
}

TEST(IGTLStreaming, ABufferOfSeveralFramesGivesTheNewestOnesOldestFirst)
{
  TestServer server;
  FrameReceiver::Settings settings = At(server.port);
  settings.bufferedFrames = 3;
  FrameReceiver receiver(settings);
  server.Accept();
  for (int i = 0; i < 5; ++i)
  {
    server.Send(ToImageMessage(Frame(16, static_cast<float>(i)), "Image", i));
  }
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (receiver.FramesReceived() < 5 && std::chrono::steady_clock::now() < deadline)
  {
    std::this_thread::sleep_for(10ms);
  }
  for (float value : { 2.0f, 3.0f, 4.0f })
  {
    const auto frame = receiver.TakeNext(1s);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->image->GetBufferPointer()[0], value);
  }
  EXPECT_FALSE(receiver.TakeNext(50ms));
  EXPECT_EQ(receiver.FramesDropped(), 2u);
}

TEST(IGTLStreaming, AReceiverWithoutABufferIsRefused)
{
  FrameReceiver::Settings settings = At(1);
  settings.bufferedFrames = 0;
  EXPECT_THROW(FrameReceiver{ settings }, std::invalid_argument);
}

TEST(IGTLStreaming, MalformedMessagesAreSkippedAndTheStreamGoesOn)
{
  TestServer server;
  FrameReceiver receiver(At(server.port, 32 * 32));
  server.Accept();

  // A CRC mismatch: one pixel changed after packing.
  auto corrupt = ToImageMessage(Frame(16, 1.0f), "Image", 1.0);
  corrupt->Pack();
  static_cast<char *>(corrupt->GetPackPointer())[corrupt->GetPackSize() - 1] ^= 0x55;
  ASSERT_NE(server.connection->Send(corrupt->GetPackPointer(), static_cast<int>(corrupt->GetPackSize())), 0);
  // More pixels than the receiver takes.
  server.Send(ToImageMessage(Frame(64, 2.0f), "Image", 2.0));
  // A body too short for its image header.
  igtl_header header{};
  header.version = 1;
  std::strncpy(header.name, "IMAGE", IGTL_HEADER_TYPE_SIZE);
  std::strncpy(header.device_name, "Image", IGTL_HEADER_NAME_SIZE);
  header.body_size = 8;
  igtl_header_convert_byte_order(&header);
  ASSERT_NE(server.connection->Send(&header, IGTL_HEADER_SIZE), 0);
  const char eightBytes[8] = {};
  ASSERT_NE(server.connection->Send(eightBytes, 8), 0);
  // Then a good frame.
  server.Send(ToImageMessage(Frame(16, 4.0f), "Image", 4.0));

  const auto frame = receiver.TakeNext(5s);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->image->GetBufferPointer()[0], 4.0f);
  EXPECT_EQ(receiver.MessagesRejected(), 3u);
  const auto events = receiver.TakeEvents();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_NE(events[0].find("CRC"), std::string::npos) << events[0];
}

TEST(IGTLStreaming, TheEndOfTheInputIsReported)
{
  TestServer server;
  FrameReceiver receiver(At(server.port));
  server.Accept();
  server.Send(ToImageMessage(Frame(16, 1.0f), "Image", 1.0));
  server.connection->CloseSocket();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!receiver.Ended() && std::chrono::steady_clock::now() < deadline)
  {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(receiver.Ended());
  EXPECT_TRUE(receiver.TakeNext(0ms)); // the last frame can still be taken
  EXPECT_FALSE(receiver.TakeNext(0ms));
}

TEST(IGTLStreaming, AnUnreachableServerIsAClearError)
{
  int port = 0;
  {
    TestServer closed;
    port = closed.port;
  }
  EXPECT_THROW(FrameReceiver receiver(At(port)), std::runtime_error);
}

TEST(IGTLStreaming, TheResultServerKeepsServingWhenAConsumerLeaves)
{
  ResultServer results(0);
  auto first = igtl::ClientSocket::New();
  auto second = igtl::ClientSocket::New();
  ASSERT_EQ(first->ConnectToServer("127.0.0.1", results.Port()), 0);
  ASSERT_EQ(second->ConnectToServer("127.0.0.1", results.Port()), 0);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (results.Consumers() < 2 && std::chrono::steady_clock::now() < deadline)
  {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(results.Consumers(), 2u);
  first->CloseSocket();
  for (int i = 0; i < 20 && results.Consumers() > 1; ++i)
  {
    results.Broadcast({ ToStringMessage("rate=15", "Respiration", i).GetPointer() });
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(results.Consumers(), 1u);
  results.Broadcast({ ToStringMessage("rate=16", "Respiration", 99.0).GetPointer() });

  // The second consumer got every message: read up to the last one.
  std::string last;
  for (int i = 0; i < 100 && last != "rate=16"; ++i)
  {
    auto header = igtl::MessageHeader::New();
    header->InitPack();
    ASSERT_EQ(second->Receive(header->GetPackPointer(), header->GetPackSize()), header->GetPackSize());
    header->Unpack();
    auto text = igtl::StringMessage::New();
    text->SetMessageHeader(header);
    text->AllocatePack();
    ASSERT_EQ(second->Receive(text->GetPackBodyPointer(), text->GetPackBodySize()), text->GetPackBodySize());
    text->Unpack(1);
    last = text->GetString();
  }
  EXPECT_EQ(last, "rate=16");
  second->CloseSocket();
}
