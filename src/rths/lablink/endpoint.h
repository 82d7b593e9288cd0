// rths lablink: network endpoints and the loopback rule shared by the UDP lab link and the
// SimApp TCP server.
//
// An endpoint is "HOST:PORT" with an IPv4 address or a host name that resolves to one
// ("localhost"). The lab link stays on this machine by default: any address outside
// 127.0.0.0/8 is refused before a socket is opened, unless the caller passes allow_remote.
#pragma once

#include <netinet/in.h>

#include <string>
#include <string_view>

namespace rths::lablink {

struct Endpoint {
  std::string host;
  int port = 0;
  std::string ToString() const;
};

// "HOST:PORT" → {host, port}; port 0..65535. Throws rths::ConfigError naming the text and what
// is allowed ("lab endpoint 'foo': expected HOST:PORT, e.g. 127.0.0.1:5500").
Endpoint ParseEndpoint(std::string_view text);

// Resolves the host to an IPv4 socket address (std::runtime_error naming the host when it does
// not resolve) and applies the loopback rule: throws std::runtime_error saying how to allow a
// remote address when it is outside 127.0.0.0/8 and !allow_remote. `what` starts the message.
sockaddr_in ResolveEndpoint(const Endpoint& e, bool allow_remote, std::string_view what);

bool IsLoopback(const sockaddr_in& a) noexcept;

}  // namespace rths::lablink
