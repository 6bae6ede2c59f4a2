#ifndef uraftIGTLListeningSocket_h
#define uraftIGTLListeningSocket_h

#include <igtlServerSocket.h>

namespace uraft::live
{

/** igtl::ServerSocket that can listen again on a port whose last connection is still in TIME_WAIT, as a restarted
 *  server must (OpenIGTLink 1.11's CreateServer does not set SO_REUSEADDR, and such a port stays taken for a
 *  minute). */
class ListeningSocket : public igtl::ServerSocket
{
public:
  using Self = ListeningSocket;
  using Superclass = igtl::ServerSocket;
  using Pointer = igtl::SmartPointer<Self>;
  igtlTypeMacro(ListeningSocket, igtl::ServerSocket)
  igtlNewMacro(ListeningSocket)

  /** Listens on `port` (0: a free one, see GetServerPort); 0 on success, -1 on error, as CreateServer. */
  int Listen(int port);

protected:
  ListeningSocket() = default;
  ~ListeningSocket() override = default;
};

} // namespace uraft::live

#endif
