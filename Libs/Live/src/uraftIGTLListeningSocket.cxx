#include "uraftIGTLListeningSocket.h"

#include <sys/socket.h>

namespace uraft::live
{

int
ListeningSocket::Listen(int port)
{
  if (m_SocketDescriptor != -1)
  {
    CloseSocket(m_SocketDescriptor);
  }
  m_SocketDescriptor = CreateSocket();
  if (m_SocketDescriptor < 0)
  {
    return -1;
  }
  const int reuse = 1;
  ::setsockopt(m_SocketDescriptor, SOL_SOCKET, SO_REUSEADDR, &reuse, sizeof(reuse));
  if (BindSocket(m_SocketDescriptor, port) != 0 || Superclass::Listen(m_SocketDescriptor) != 0)
  {
    CloseSocket(m_SocketDescriptor);
    m_SocketDescriptor = -1;
    return -1;
  }
  return 0;
}

} // namespace uraft::live
