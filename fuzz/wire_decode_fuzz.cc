// libFuzzer target: the lab-link wire-format decoder (rths/lablink/wire.h).
//
// Decode must never read outside the datagram, never crash, and accept only what the format
// allows. Oracle: a datagram that decodes re-encodes to exactly the same bytes (so Decode accepts
// nothing Encode would not produce), and a layout block that decodes re-encodes identically.
// Each input is tried as given and once more with its last four bytes replaced by the correct
// CRC-32, so that mutations reach the checks behind the checksum (counts, values, layouts).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "rths/lablink/wire.h"

using namespace rths::lablink;

namespace {

void Check(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  Header h;
  std::span<const std::uint8_t> payload;
  if (Decode(in, &h, &payload) != DecodeError::kOk) return;

  DatagramBuffer again;
  std::size_t n = 0;
  if (h.type == MessageType::kCommand || h.type == MessageType::kFeedback) {
    double values[kMaxChannels];
    if (payload.size() != 8u * h.count || h.count > kMaxChannels) std::abort();
    DecodeValues(payload, {values, h.count});
    n = EncodeValues(h.type, h.session, h.sequence, h.tick, {values, h.count}, again);
  } else {
    n = EncodeBytes(h.type, h.session, h.sequence, h.tick, payload, again);
  }
  if (n != size || std::memcmp(again.data(), data, size) != 0) std::abort();

  if (h.type == MessageType::kHello || h.type == MessageType::kWelcome) {
    Layout l;
    if (DecodeLayout(payload, &l) == DecodeError::kOk) {
      const std::vector<std::uint8_t> block = EncodeLayout(l);  // must not throw for a decoded layout
      if (block.size() != payload.size() || std::memcmp(block.data(), payload.data(), block.size()) != 0)
        std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Check(data, size);
  if (size >= kHeaderBytes + kCrcBytes && size <= kMaxDatagramBytes) {
    DatagramBuffer fixed;
    std::memcpy(fixed.data(), data, size);
    const std::uint32_t crc = Crc32({fixed.data(), size - kCrcBytes});
    for (int i = 0; i < 4; ++i) fixed[size - kCrcBytes + i] = static_cast<std::uint8_t>(crc >> (8 * i));
    Check(fixed.data(), size);
  }
  return 0;
}
