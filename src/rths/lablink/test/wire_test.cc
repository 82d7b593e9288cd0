#include "rths/lablink/wire.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "rths/core/testing/limit_malloc.h"

namespace rths::lablink {
namespace wire_test {

std::span<const std::uint8_t> Bytes(const DatagramBuffer& b, std::size_t n) { return {b.data(), n}; }

TEST(Wire, Crc32MatchesTheStandardCheckValue) {
  // The CRC-32/ISO-HDLC check value of "123456789" (the zlib / IEEE 802.3 CRC).
  const char* s = "123456789";
  EXPECT_EQ(Crc32({reinterpret_cast<const std::uint8_t*>(s), 9}), 0xCBF43926u);
  EXPECT_EQ(Crc32({}), 0u);
}

TEST(Wire, CommandBytesFollowTheDocumentedLayout) {
  DatagramBuffer b;
  const double v[2] = {1.0, -2.0};
  const std::size_t n = EncodeValues(MessageType::kCommand, 0x11223344u, 0xA1B2C3D4u,
                                     0x0102030405060708ull, v, b);
  ASSERT_EQ(n, 26u + 16u + 4u);
  const std::uint8_t want[42] = {
      'R', 'T', 'H', 'S', 0x01, 0x00, 0x04, 0x00,              // magic, version 1, COMMAND
      0x44, 0x33, 0x22, 0x11, 0xD4, 0xC3, 0xB2, 0xA1,          // session, sequence (LE)
      0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,          // tick (LE)
      0x02, 0x00,                                              // count = 2
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,          // 1.0 (IEEE-754, LE)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0};         // -2.0
  EXPECT_EQ(std::memcmp(b.data(), want, 42), 0);
  const std::uint32_t crc = Crc32({b.data(), 42});
  EXPECT_EQ(b[42] | (b[43] << 8) | (b[44] << 16) | (static_cast<std::uint32_t>(b[45]) << 24), crc);

  Header h;
  std::span<const std::uint8_t> payload;
  ASSERT_EQ(Decode(Bytes(b, n), &h, &payload), DecodeError::kOk);
  EXPECT_EQ(h.type, MessageType::kCommand);
  EXPECT_EQ(h.session, 0x11223344u);
  EXPECT_EQ(h.sequence, 0xA1B2C3D4u);
  EXPECT_EQ(h.tick, 0x0102030405060708ull);
  EXPECT_EQ(h.count, 2);
  double out[2];
  DecodeValues(payload, out);
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], -2.0);
}

TEST(Wire, DecodeRejectsEverySingleByteCorruption) {
  DatagramBuffer b;
  const double v[3] = {0.125, 1e5, -7.5};
  const std::size_t n = EncodeValues(MessageType::kFeedback, 7, 9, 1234, v, b);
  for (std::size_t i = 0; i < n; ++i) {
    for (int x = 1; x < 256; ++x) {
      DatagramBuffer c = b;
      c[i] ^= static_cast<std::uint8_t>(x);
      ASSERT_NE(Decode(Bytes(c, n), nullptr, nullptr), DecodeError::kOk) << "byte " << i << " xor " << x;
    }
  }
}

TEST(Wire, DecodeRejectsEveryTruncationAndExtension) {
  DatagramBuffer b;
  const double v[4] = {1, 2, 3, 4};
  const std::size_t n = EncodeValues(MessageType::kCommand, 1, 2, 3, v, b);
  ASSERT_EQ(Decode(Bytes(b, n), nullptr, nullptr), DecodeError::kOk);
  for (std::size_t len = 0; len < n; ++len)
    EXPECT_NE(Decode(Bytes(b, len), nullptr, nullptr), DecodeError::kOk) << len;
  EXPECT_EQ(Decode(Bytes(b, n + 1), nullptr, nullptr), DecodeError::kBadLength);
  std::array<std::uint8_t, kMaxDatagramBytes + 1> big{};
  EXPECT_EQ(Decode(big, nullptr, nullptr), DecodeError::kTooLong);
}

TEST(Wire, NamedErrorsForMagicVersionTypeAndValues) {
  DatagramBuffer b;
  const double v[1] = {1};
  const std::size_t n = EncodeValues(MessageType::kCommand, 1, 2, 3, v, b);
  DatagramBuffer c = b;
  c[0] = 'X';
  EXPECT_EQ(Decode(Bytes(c, n), nullptr, nullptr), DecodeError::kBadMagic);
  c = b;
  c[4] = 2;
  EXPECT_EQ(Decode(Bytes(c, n), nullptr, nullptr), DecodeError::kBadVersion);
  c = b;
  c[6] = 7;
  EXPECT_EQ(Decode(Bytes(c, n), nullptr, nullptr), DecodeError::kBadType);
  const double nan[1] = {std::numeric_limits<double>::quiet_NaN()};
  const std::size_t m = EncodeValues(MessageType::kCommand, 1, 2, 3, nan, b);
  EXPECT_EQ(Decode(Bytes(b, m), nullptr, nullptr), DecodeError::kBadValue);
  EXPECT_EQ(DecodeErrorText(DecodeError::kBadChecksum), "CRC-32 mismatch");
}

TEST(Wire, ChannelLimit) {
  DatagramBuffer b;
  std::array<double, kMaxChannels + 1> v{};
  EXPECT_GT(EncodeValues(MessageType::kCommand, 1, 1, 1, std::span(v).first(kMaxChannels), b), 0u);
  EXPECT_EQ(EncodeValues(MessageType::kCommand, 1, 1, 1, v, b), 0u);
  std::array<std::uint8_t, 40> small{};
  EXPECT_EQ(EncodeValues(MessageType::kCommand, 1, 1, 1, std::span(v).first(2), small), 0u);
}

TEST(Wire, EncodeAndDecodeAllocateNothing) {
  DatagramBuffer b;
  std::array<double, kMaxChannels> v{}, out{};
  rths::testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    const std::size_t n = EncodeValues(MessageType::kFeedback, 1, k, k, v, b);
    Header h;
    std::span<const std::uint8_t> p;
    if (Decode(Bytes(b, n), &h, &p) == DecodeError::kOk) DecodeValues(p, out);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(Wire, LayoutBlockRoundTripsAndIsChecked) {
  const Layout l{1024.0, {"x_cmd_m", "current_A"}, {"force_N", "x_meas_m"}};
  const std::vector<std::uint8_t> block = EncodeLayout(l);
  // f64 + 2 counts + (1+7) + (1+9) + (1+7) + (1+8)
  EXPECT_EQ(block.size(), 8u + 2u + 8u + 10u + 8u + 9u);
  EXPECT_EQ(block[8], 2);
  EXPECT_EQ(block[10], 7);
  Layout back;
  ASSERT_EQ(DecodeLayout(block, &back), DecodeError::kOk);
  EXPECT_EQ(back, l);
  for (std::size_t len = 0; len < block.size(); ++len)
    EXPECT_NE(DecodeLayout(std::span(block).first(len), &back), DecodeError::kOk) << len;

  EXPECT_THROW(EncodeLayout({0.0, {"a"}, {"b"}}), std::runtime_error);
  EXPECT_THROW(EncodeLayout({100.0, {}, {"b"}}), std::runtime_error);
  try {
    EncodeLayout({100.0, {"a b"}, {"f"}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("command channel 0 name 'a b'"), std::string::npos) << e.what();
  }
}

TEST(Wire, LayoutDifferenceNamesWhatDiffers) {
  const Layout a{1024.0, {"x"}, {"force"}}, b{4096.0, {"x"}, {"f"}};
  EXPECT_EQ(DescribeLayoutDifference(a, a), "");
  EXPECT_EQ(DescribeLayoutDifference(a, b),
            "rate 1024 Hz here, 4096 Hz at the rig; feedback channel 0: 'force' here, 'f' at the rig");
}

// fuzz/make_wire_corpus.py encodes datagrams from the documented format with Python's struct and
// zlib: an independent encoder, which Decode must accept, and whose invalid seeds it must refuse.
TEST(Wire, DatagramsFromAnIndependentEncoderDecode) {
  auto read = [](const char* name) {
    std::ifstream in(std::string(RTHS_SOURCE_DIR) + "/fuzz/corpus/wire_decode/" + name, std::ios::binary);
    EXPECT_TRUE(in) << name;
    return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  Header h;
  std::span<const std::uint8_t> p;
  const auto cmd = read("command_2ch");
  ASSERT_EQ(Decode(cmd, &h, &p), DecodeError::kOk);
  EXPECT_EQ(h.type, MessageType::kCommand);
  EXPECT_EQ(h.session, 0x1234ABCDu);
  EXPECT_EQ(h.tick, 41u);
  EXPECT_EQ(h.sequence, 42u);
  double v[2];
  DecodeValues(p, v);
  EXPECT_EQ(v[0], 0.0125);
  EXPECT_EQ(v[1], 0.8);
  const auto hello = read("hello");
  ASSERT_EQ(Decode(hello, &h, &p), DecodeError::kOk);
  Layout l;
  ASSERT_EQ(DecodeLayout(p, &l), DecodeError::kOk);
  EXPECT_EQ(l, (Layout{1024.0, {"x_cmd_m", "current_A"}, {"force_N", "x_meas_m"}}));
  EXPECT_EQ(Decode(read("bye"), &h, &p), DecodeError::kOk);
  EXPECT_EQ(Decode(read("bad_crc"), &h, &p), DecodeError::kBadChecksum);
  EXPECT_EQ(Decode(read("version2"), &h, &p), DecodeError::kBadVersion);
  EXPECT_EQ(Decode(read("bad_count"), &h, &p), DecodeError::kBadLength);
  EXPECT_EQ(Decode(read("nan_value"), &h, &p), DecodeError::kBadValue);
}

}  // namespace wire_test
}  // namespace rths::lablink
