// rths lablink: the lab-link wire format (version 1), byte for byte in docs/lab-link.md.
//
// One datagram = header (26 bytes) + payload + CRC-32 (4 bytes), every field little-endian,
// encoded and decoded byte by byte (no struct punning, so the host's byte order and padding
// never leak onto the wire):
//
//   offset  size  field
//        0     4  magic "RTHS" (0x52 0x54 0x48 0x53)
//        4     2  version (u16) = 1
//        6     2  type (u16): 1 HELLO, 2 WELCOME, 3 REJECT, 4 COMMAND, 5 FEEDBACK, 6 BYE
//        8     4  session id (u32), chosen by the client, echoed by the rig
//       12     4  sequence number (u32), per sender, +1 for every datagram it sends
//       16     8  tick (u64): the model step the datagram belongs to
//       24     2  payload count (u16): f64 values for COMMAND/FEEDBACK, bytes otherwise
//       26     …  payload
//  26+len      4  CRC-32 (IEEE 802.3 / zlib: reflected poly 0xEDB88320, init and final xor
//                 0xFFFFFFFF) over bytes [0, 26+len)
//
// COMMAND/FEEDBACK payloads are IEEE-754 binary64 values (at most kMaxChannels); HELLO/WELCOME
// carry the layout block (rate and channel names, EncodeLayout), REJECT a UTF-8 reason, BYE
// nothing. Decode() checks everything and never reads outside the span it is given; Encode*
// and Decode allocate nothing and never throw (the step path uses them).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rths::lablink {

inline constexpr std::uint8_t kMagic[4] = {'R', 'T', 'H', 'S'};
inline constexpr std::uint16_t kWireVersion = 1;
inline constexpr std::size_t kHeaderBytes = 26;
inline constexpr std::size_t kCrcBytes = 4;
inline constexpr std::size_t kMaxDatagramBytes = 1472;  // one Ethernet-MTU UDP payload
inline constexpr std::size_t kMaxPayloadBytes = kMaxDatagramBytes - kHeaderBytes - kCrcBytes;
inline constexpr int kMaxChannels = 32;                 // per direction
inline constexpr std::size_t kMaxNameBytes = 64;

enum class MessageType : std::uint16_t {
  kHello = 1,
  kWelcome = 2,
  kReject = 3,
  kCommand = 4,
  kFeedback = 5,
  kBye = 6,
};
std::string_view MessageTypeName(MessageType t) noexcept;

// The channel layout both ends must agree on: the loop rate and the channel names, in order.
struct Layout {
  double rate_hz = 0;
  std::vector<std::string> command, feedback;
  bool operator==(const Layout&) const = default;
};

// "" when equal, else what differs in one line, e.g.
// "rate 1024 Hz here, 4096 Hz at the rig; feedback channel 0: 'force' here, 'f' at the rig".
std::string DescribeLayoutDifference(const Layout& here, const Layout& there,
                                     std::string_view there_name = "at the rig");

struct Header {
  MessageType type = MessageType::kBye;
  std::uint32_t session = 0;
  std::uint32_t sequence = 0;
  std::uint64_t tick = 0;
  std::uint16_t count = 0;
};

enum class DecodeError {
  kOk = 0,
  kTooShort,     // fewer than header + CRC bytes
  kTooLong,      // more than kMaxDatagramBytes
  kBadMagic,
  kBadVersion,
  kBadType,
  kBadLength,    // the count does not match the datagram's length (or exceeds the limits)
  kBadChecksum,
  kBadValue,     // a non-finite f64 in COMMAND/FEEDBACK
};
std::string_view DecodeErrorText(DecodeError e) noexcept;

// A datagram buffer of the maximum size (no allocation).
using DatagramBuffer = std::array<std::uint8_t, kMaxDatagramBytes>;

// CRC-32 (IEEE 802.3, as zlib's crc32()): Crc32("123456789") == 0xCBF43926.
std::uint32_t Crc32(std::span<const std::uint8_t> bytes) noexcept;

// COMMAND/FEEDBACK: the values as f64. Returns the datagram size, 0 when more than
// kMaxChannels values or `out` is too small.
std::size_t EncodeValues(MessageType type, std::uint32_t session, std::uint32_t sequence,
                         std::uint64_t tick, std::span<const double> values,
                         std::span<std::uint8_t> out) noexcept;

// HELLO/WELCOME/REJECT/BYE: raw payload bytes. Returns the datagram size, 0 when it does not fit.
std::size_t EncodeBytes(MessageType type, std::uint32_t session, std::uint32_t sequence,
                        std::uint64_t tick, std::span<const std::uint8_t> payload,
                        std::span<std::uint8_t> out) noexcept;

// Checks a received datagram: length, magic, version, type, count against the length, CRC and
// (COMMAND/FEEDBACK) finite values. On kOk fills the header and points `payload` into `datagram`.
DecodeError Decode(std::span<const std::uint8_t> datagram, Header* header,
                   std::span<const std::uint8_t>* payload) noexcept;

// Reads the f64 values of a decoded COMMAND/FEEDBACK payload into out[0, min(count, out.size())).
void DecodeValues(std::span<const std::uint8_t> payload, std::span<double> out) noexcept;

// The HELLO/WELCOME layout block:
//   f64 rate_hz | u8 n_command | u8 n_feedback | n_command + n_feedback names, each u8 length
//   (1..64) + that many bytes, printable ASCII 0x21..0x7E.
// EncodeLayout throws std::runtime_error naming the offending field when the layout cannot be
// sent (rate not finite and > 0, 1..32 channels each way, name length or characters).
std::vector<std::uint8_t> EncodeLayout(const Layout& layout);
// kBadLength / kBadValue with nothing written to `layout` when the block is malformed.
DecodeError DecodeLayout(std::span<const std::uint8_t> block, Layout* layout);

}  // namespace rths::lablink
