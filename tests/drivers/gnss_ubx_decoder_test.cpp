#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "strata/core/random.hpp"
#include "strata/drivers/gnss/ubx_decoder.hpp"
#include "strata/drivers/gnss/ubx_protocol.hpp"

namespace strata::drivers::gnss {
namespace {

std::vector<std::uint8_t> frame(std::uint8_t cls, std::uint8_t id, std::vector<std::uint8_t> payload) {
  std::vector<std::uint8_t> f{0xB5, 0x62, cls, id, static_cast<std::uint8_t>(payload.size()),
                              static_cast<std::uint8_t>(payload.size() >> 8)};
  for (const std::uint8_t b : payload) f.push_back(b);  // (insert trips a GCC 12 -Warray-bounds false positive)
  const UbxChecksum ck = ubx_checksum(std::span<const std::uint8_t>(f.data() + 2, f.size() - 2));
  f.push_back(ck.a);
  f.push_back(ck.b);
  return f;
}

struct Collect final : UbxFrameSink {
  std::vector<std::vector<std::uint8_t>> payloads;
  std::vector<std::uint8_t> ids;
  void on_frame(const UbxFrame& f) override {
    payloads.emplace_back(f.payload.begin(), f.payload.end());
    ids.push_back(f.id);
  }
};

std::vector<std::uint8_t> concat(std::initializer_list<std::vector<std::uint8_t>> parts) {
  std::vector<std::uint8_t> all;
  for (const auto& p : parts) {
    for (const std::uint8_t b : p) all.push_back(b);
  }
  return all;
}

TEST(UbxDecoder, SameFramesWhateverTheChunking) {
  const auto stream = concat({frame(0x01, 0x07, std::vector<std::uint8_t>(92, 0x11)), frame(0x0A, 0x04, {}),
                              frame(0x01, 0x07, std::vector<std::uint8_t>(92, 0x22))});
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    UbxDecoder d;
    Collect c;
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      d.feed(std::span<const std::uint8_t>(stream.data() + i, std::min(chunk, stream.size() - i)), c);
    }
    ASSERT_EQ(c.ids.size(), 3u) << "chunk " << chunk;
    EXPECT_EQ(c.payloads[2][91], 0x22);
    EXPECT_TRUE(c.payloads[1].empty());
    EXPECT_EQ(d.counters().discarded_bytes, 0u);
  }
}

TEST(UbxDecoder, GarbageBeforeAndBetweenFramesIsSkippedAndCounted) {
  const std::vector<std::uint8_t> garbage{0x00, 0xB5, 0x00, 0x62, 0xB5, 0xB5, 0x13};
  const auto stream = concat({garbage, frame(0x01, 0x07, std::vector<std::uint8_t>(92, 1)), garbage,
                              frame(0x01, 0x07, std::vector<std::uint8_t>(92, 2))});
  UbxDecoder d;
  Collect c;
  d.feed(stream, c);
  EXPECT_EQ(c.ids.size(), 2u);
  EXPECT_EQ(d.counters().discarded_bytes, 2 * garbage.size());
}

TEST(UbxDecoder, CorruptByteCostsOnlyItsFrame) {
  auto bad = frame(0x01, 0x07, std::vector<std::uint8_t>(92, 3));
  bad[50] ^= 0x40;
  const auto stream = concat({bad, frame(0x01, 0x07, std::vector<std::uint8_t>(92, 4))});
  UbxDecoder d;
  Collect c;
  d.feed(stream, c);
  ASSERT_EQ(c.ids.size(), 1u);
  EXPECT_EQ(c.payloads[0][0], 4);
  EXPECT_EQ(d.counters().checksum_errors, 1u);
}

TEST(UbxDecoder, DroppedByteDoesNotSwallowTheNextFrame) {
  // A lost byte makes the decoder read into the next frame; the rescan finds that frame's sync.
  auto first = frame(0x01, 0x07, std::vector<std::uint8_t>(92, 5));
  first.erase(first.begin() + 40);
  const auto stream = concat({first, frame(0x01, 0x07, std::vector<std::uint8_t>(92, 6)),
                              frame(0x01, 0x07, std::vector<std::uint8_t>(92, 7))});
  UbxDecoder d;
  Collect c;
  d.feed(stream, c);
  ASSERT_EQ(c.ids.size(), 2u);
  EXPECT_EQ(c.payloads[0][0], 6);
  EXPECT_EQ(c.payloads[1][0], 7);
  EXPECT_EQ(d.counters().checksum_errors, 1u);
}

TEST(UbxDecoder, OversizeLengthIsRejectedAndScanningGoesOn) {
  const std::vector<std::uint8_t> liar{0xB5, 0x62, 0x01, 0x07, 0xFF, 0x7F};
  const auto stream = concat({liar, frame(0x01, 0x07, std::vector<std::uint8_t>(92, 8))});
  UbxDecoder d;
  Collect c;
  d.feed(stream, c);
  ASSERT_EQ(c.ids.size(), 1u);
  EXPECT_EQ(d.counters().oversize_frames, 1u);
}

TEST(UbxDecoder, RandomNoiseNeverYieldsABadFrame) {
  core::Rng rng(11);
  std::vector<std::uint8_t> noise(200000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng.below(256));
  // Sprinkle sync patterns so the decoder has to work.
  for (std::size_t i = 0; i + 1 < noise.size(); i += 97) {
    noise[i] = 0xB5;
    noise[i + 1] = 0x62;
  }
  UbxDecoder d;
  Collect c;
  d.feed(noise, c);
  // A frame in noise needs a matching 16-bit checksum: about one in 65536 attempts.
  EXPECT_LT(c.ids.size(), 5u);
  EXPECT_GT(d.counters().checksum_errors + d.counters().oversize_frames, 1000u);
}

}  // namespace
}  // namespace strata::drivers::gnss
