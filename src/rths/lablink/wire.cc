#include "rths/lablink/wire.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rths::lablink {
namespace {

// Little-endian field access, byte by byte.
void Put16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void Put32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void Put64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint16_t Get16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t Get32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
std::uint64_t Get64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = MakeCrcTable();

bool IsValueType(MessageType t) noexcept {
  return t == MessageType::kCommand || t == MessageType::kFeedback;
}

std::size_t Finish(MessageType type, std::uint32_t session, std::uint32_t sequence,
                   std::uint64_t tick, std::uint16_t count, std::size_t payload_bytes,
                   std::uint8_t* p) noexcept {
  std::memcpy(p, kMagic, 4);
  Put16(p + 4, kWireVersion);
  Put16(p + 6, static_cast<std::uint16_t>(type));
  Put32(p + 8, session);
  Put32(p + 12, sequence);
  Put64(p + 16, tick);
  Put16(p + 24, count);
  const std::size_t body = kHeaderBytes + payload_bytes;
  Put32(p + body, Crc32({p, body}));
  return body + kCrcBytes;
}

bool NameOk(std::string_view s) {
  if (s.empty() || s.size() > kMaxNameBytes) return false;
  for (unsigned char c : s)
    if (c < 0x21 || c > 0x7E) return false;
  return true;
}

}  // namespace

std::string_view MessageTypeName(MessageType t) noexcept {
  switch (t) {
    case MessageType::kHello: return "HELLO";
    case MessageType::kWelcome: return "WELCOME";
    case MessageType::kReject: return "REJECT";
    case MessageType::kCommand: return "COMMAND";
    case MessageType::kFeedback: return "FEEDBACK";
    case MessageType::kBye: return "BYE";
  }
  return "unknown";
}

std::string_view DecodeErrorText(DecodeError e) noexcept {
  switch (e) {
    case DecodeError::kOk: return "ok";
    case DecodeError::kTooShort: return "datagram shorter than header and checksum (30 bytes)";
    case DecodeError::kTooLong: return "datagram longer than 1472 bytes";
    case DecodeError::kBadMagic: return "bad magic (expected \"RTHS\")";
    case DecodeError::kBadVersion: return "unsupported wire version (this end speaks 1)";
    case DecodeError::kBadType: return "unknown message type";
    case DecodeError::kBadLength: return "payload count does not match the datagram length";
    case DecodeError::kBadChecksum: return "CRC-32 mismatch";
    case DecodeError::kBadValue: return "non-finite value in the payload";
  }
  return "unknown decode error";
}

std::string DescribeLayoutDifference(const Layout& here, const Layout& there,
                                     std::string_view there_name) {
  std::string out;
  auto add = [&](const std::string& s) {
    if (!out.empty()) out += "; ";
    out += s;
  };
  if (here.rate_hz != there.rate_hz)
    add(fmt::format("rate {} Hz here, {} Hz {}", here.rate_hz, there.rate_hz, there_name));
  auto channels = [&](const char* what, const std::vector<std::string>& a,
                      const std::vector<std::string>& b) {
    if (a.size() != b.size())
      add(fmt::format("{} {} channels here, {} {}", a.size(), what, b.size(), there_name));
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      if (a[i] != b[i])
        add(fmt::format("{} channel {}: '{}' here, '{}' {}", what, i, a[i], b[i], there_name));
  };
  channels("command", here.command, there.command);
  channels("feedback", here.feedback, there.feedback);
  return out;
}

std::uint32_t Crc32(std::span<const std::uint8_t> bytes) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) c = kCrcTable[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::size_t EncodeValues(MessageType type, std::uint32_t session, std::uint32_t sequence,
                         std::uint64_t tick, std::span<const double> values,
                         std::span<std::uint8_t> out) noexcept {
  if (values.size() > static_cast<std::size_t>(kMaxChannels)) return 0;
  const std::size_t need = kHeaderBytes + 8 * values.size() + kCrcBytes;
  if (out.size() < need) return 0;
  std::uint8_t* p = out.data();
  for (std::size_t i = 0; i < values.size(); ++i)
    Put64(p + kHeaderBytes + 8 * i, std::bit_cast<std::uint64_t>(values[i]));
  return Finish(type, session, sequence, tick, static_cast<std::uint16_t>(values.size()),
                8 * values.size(), p);
}

std::size_t EncodeBytes(MessageType type, std::uint32_t session, std::uint32_t sequence,
                        std::uint64_t tick, std::span<const std::uint8_t> payload,
                        std::span<std::uint8_t> out) noexcept {
  if (payload.size() > kMaxPayloadBytes) return 0;
  const std::size_t need = kHeaderBytes + payload.size() + kCrcBytes;
  if (out.size() < need) return 0;
  if (!payload.empty()) std::memcpy(out.data() + kHeaderBytes, payload.data(), payload.size());
  return Finish(type, session, sequence, tick, static_cast<std::uint16_t>(payload.size()),
                payload.size(), out.data());
}

DecodeError Decode(std::span<const std::uint8_t> d, Header* header,
                   std::span<const std::uint8_t>* payload) noexcept {
  if (d.size() < kHeaderBytes + kCrcBytes) return DecodeError::kTooShort;
  if (d.size() > kMaxDatagramBytes) return DecodeError::kTooLong;
  const std::uint8_t* p = d.data();
  if (std::memcmp(p, kMagic, 4) != 0) return DecodeError::kBadMagic;
  if (Get16(p + 4) != kWireVersion) return DecodeError::kBadVersion;
  const std::uint16_t type = Get16(p + 6);
  if (type < 1 || type > 6) return DecodeError::kBadType;
  const auto t = static_cast<MessageType>(type);
  const std::uint16_t count = Get16(p + 24);
  const std::size_t unit = IsValueType(t) ? 8 : 1;
  if (IsValueType(t) && count > kMaxChannels) return DecodeError::kBadLength;
  if (t == MessageType::kBye && count != 0) return DecodeError::kBadLength;
  const std::size_t body = kHeaderBytes + unit * count;
  if (d.size() != body + kCrcBytes) return DecodeError::kBadLength;
  if (Crc32(d.first(body)) != Get32(p + body)) return DecodeError::kBadChecksum;
  if (IsValueType(t)) {
    for (std::size_t i = 0; i < count; ++i)
      if (!std::isfinite(std::bit_cast<double>(Get64(p + kHeaderBytes + 8 * i))))
        return DecodeError::kBadValue;
  }
  if (header) *header = Header{t, Get32(p + 8), Get32(p + 12), Get64(p + 16), count};
  if (payload) *payload = d.subspan(kHeaderBytes, unit * count);
  return DecodeError::kOk;
}

void DecodeValues(std::span<const std::uint8_t> payload, std::span<double> out) noexcept {
  const std::size_t n = std::min(payload.size() / 8, out.size());
  for (std::size_t i = 0; i < n; ++i)
    out[i] = std::bit_cast<double>(Get64(payload.data() + 8 * i));
}

std::vector<std::uint8_t> EncodeLayout(const Layout& l) {
  if (!(std::isfinite(l.rate_hz) && l.rate_hz > 0))
    throw std::runtime_error(fmt::format("lab link layout: rate_hz = {}: must be finite and > 0", l.rate_hz));
  auto check = [](const char* what, const std::vector<std::string>& names) {
    if (names.empty() || names.size() > static_cast<std::size_t>(kMaxChannels))
      throw std::runtime_error(fmt::format("lab link layout: {} channels = {}: allowed 1..{}", what,
                                           names.size(), kMaxChannels));
    for (std::size_t i = 0; i < names.size(); ++i)
      if (!NameOk(names[i]))
        throw std::runtime_error(fmt::format(
            "lab link layout: {} channel {} name '{}': allowed 1..{} printable ASCII characters "
            "without spaces", what, i, names[i], kMaxNameBytes));
  };
  check("command", l.command);
  check("feedback", l.feedback);
  std::vector<std::uint8_t> b(10);
  Put64(b.data(), std::bit_cast<std::uint64_t>(l.rate_hz));
  b[8] = static_cast<std::uint8_t>(l.command.size());
  b[9] = static_cast<std::uint8_t>(l.feedback.size());
  for (const auto* names : {&l.command, &l.feedback})
    for (const auto& n : *names) {
      b.push_back(static_cast<std::uint8_t>(n.size()));
      b.insert(b.end(), n.begin(), n.end());
    }
  if (b.size() > kMaxPayloadBytes)
    throw std::runtime_error(fmt::format("lab link layout: {} bytes of channel names do not fit "
                                         "one datagram (at most {})", b.size(), kMaxPayloadBytes));
  return b;
}

DecodeError DecodeLayout(std::span<const std::uint8_t> b, Layout* layout) {
  if (b.size() < 10) return DecodeError::kBadLength;
  Layout l;
  l.rate_hz = std::bit_cast<double>(Get64(b.data()));
  if (!(std::isfinite(l.rate_hz) && l.rate_hz > 0)) return DecodeError::kBadValue;
  const int nc = b[8], nf = b[9];
  if (nc < 1 || nc > kMaxChannels || nf < 1 || nf > kMaxChannels) return DecodeError::kBadValue;
  std::size_t at = 10;
  for (int i = 0; i < nc + nf; ++i) {
    if (at >= b.size()) return DecodeError::kBadLength;
    const std::size_t len = b[at++];
    if (len > b.size() - at) return DecodeError::kBadLength;
    std::string name(reinterpret_cast<const char*>(b.data() + at), len);
    at += len;
    if (!NameOk(name)) return DecodeError::kBadValue;
    (i < nc ? l.command : l.feedback).push_back(std::move(name));
  }
  if (at != b.size()) return DecodeError::kBadLength;
  if (layout) *layout = std::move(l);
  return DecodeError::kOk;
}

}  // namespace rths::lablink
