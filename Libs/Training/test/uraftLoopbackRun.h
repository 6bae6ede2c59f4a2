#ifndef uraftLoopbackRun_h
#define uraftLoopbackRun_h

#include "uraftDistributedTraining.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace uraft
{

/** A loopback TCP port nothing listens on now, for runs whose ranks all live on this machine. */
inline int
FreeLoopbackPort()
{
  const int socket = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(socket, reinterpret_cast<sockaddr *>(&address), sizeof(address));
  socklen_t length = sizeof(address);
  ::getsockname(socket, reinterpret_cast<sockaddr *>(&address), &length);
  ::close(socket);
  return ntohs(address.sin_port);
}

/** A run of `worldSize` ranks on this machine, as rank `rank`, its rendezvous at 127.0.0.1:`port`. */
inline DistributedSettings
LoopbackRun(int port, int worldSize, int rank, int timeoutSeconds = 30)
{
  DistributedSettings settings;
  settings.masterPort = port;
  settings.worldSize = worldSize;
  settings.rank = rank;
  settings.timeout = std::chrono::seconds(timeoutSeconds);
  return settings;
}

} // namespace uraft

#endif
