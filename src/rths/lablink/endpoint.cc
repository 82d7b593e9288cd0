#include "rths/lablink/endpoint.h"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netdb.h>
#include <sys/socket.h>

#include <charconv>
#include <cstring>
#include <stdexcept>

#include "rths/core/error.h"

namespace rths::lablink {

std::string Endpoint::ToString() const { return fmt::format("{}:{}", host, port); }

Endpoint ParseEndpoint(std::string_view text) {
  auto fail = [&](std::string_view problem) -> Endpoint {
    throw ConfigError(fmt::format("lab endpoint '{}': {}; expected HOST:PORT with PORT 0..65535, "
                                  "e.g. 127.0.0.1:5500", text, problem));
  };
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos) return fail("no ':PORT'");
  const std::string_view host = text.substr(0, colon), port = text.substr(colon + 1);
  if (host.empty()) return fail("empty host");
  if (host.find(':') != std::string_view::npos) return fail("IPv6 addresses are not supported");
  int p = -1;
  const auto [ptr, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
  if (port.empty() || ec != std::errc() || ptr != port.data() + port.size() || p < 0 || p > 65535)
    return fail(fmt::format("port '{}' is not an integer in 0..65535", port));
  return Endpoint{std::string(host), p};
}

bool IsLoopback(const sockaddr_in& a) noexcept {
  return (ntohl(a.sin_addr.s_addr) >> 24) == 127;
}

sockaddr_in ResolveEndpoint(const Endpoint& e, bool allow_remote, std::string_view what) {
  if (e.port < 0 || e.port > 65535)
    throw std::runtime_error(fmt::format("{}: port {} is outside 0..65535", what, e.port));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(e.port));
  if (inet_pton(AF_INET, e.host.c_str(), &a.sin_addr) != 1) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    const int rc = getaddrinfo(e.host.c_str(), nullptr, &hints, &res);
    if (rc != 0 || res == nullptr)
      throw std::runtime_error(fmt::format("{}: host '{}' does not resolve to an IPv4 address ({})",
                                           what, e.host, gai_strerror(rc)));
    a.sin_addr = reinterpret_cast<const sockaddr_in*>(res->ai_addr)->sin_addr;
    freeaddrinfo(res);
  }
  if (!allow_remote && !IsLoopback(a)) {
    char buf[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
    throw std::runtime_error(fmt::format(
        "{}: '{}' ({}) is not a loopback address; the lab link stays on this machine "
        "(127.0.0.0/8) unless remote use is allowed explicitly (allow_remote = true, "
        "`--allow-remote` on the command line)", what, e.host, buf));
  }
  return a;
}

}  // namespace rths::lablink
