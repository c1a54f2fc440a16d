// UVC payload header parsing and D435i depth frame assembly from hand-built payloads.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "strata/drivers/d435i/depth_stream.hpp"
#include "strata/drivers/d435i/uvc_payload.hpp"

namespace strata::drivers::d435i {
namespace {

using namespace core::literals;

TEST(D435iUvcHeader, ParsesPtsScrAndMetadata) {
  const std::uint8_t p[] = {14, 0x8F, 0x10, 0x20, 0x30, 0x40, 0x01, 0x02, 0x03, 0x04, 0xFF, 0xFF, 0xAA, 0xBB, 0x55};
  const auto h = parse_uvc_header(p);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h.value().length, 14);
  EXPECT_TRUE(h.value().fid);
  EXPECT_TRUE(h.value().eof);
  EXPECT_TRUE(h.value().has_pts);
  EXPECT_TRUE(h.value().has_scr);
  EXPECT_FALSE(h.value().error);
  EXPECT_EQ(h.value().pts, 0x40302010u);
  EXPECT_EQ(h.value().scr_stc, 0x04030201u);
  EXPECT_EQ(h.value().scr_sof, 0x7FF);
  ASSERT_EQ(h.value().metadata.size(), 2u);
  EXPECT_EQ(h.value().metadata[0], 0xAA);
}

TEST(D435iUvcHeader, ErrorBitParsesButIsFlagged) {
  const std::uint8_t p[] = {2, 0x40 | 0x02, 0, 0};
  const auto h = parse_uvc_header(p);
  ASSERT_TRUE(h.ok());
  EXPECT_TRUE(h.value().error);
  EXPECT_FALSE(h.value().has_pts);
  EXPECT_FALSE(h.value().fid);
}

TEST(D435iUvcHeader, RejectsShortHeaders) {
  const std::uint8_t one[] = {2};
  EXPECT_FALSE(parse_uvc_header(one).ok());
  const std::uint8_t len1[] = {1, 0x00, 0};
  EXPECT_FALSE(parse_uvc_header(len1).ok());
  const std::uint8_t past_end[] = {12, 0x00, 0, 0};
  EXPECT_FALSE(parse_uvc_header(past_end).ok());
  const std::uint8_t no_room_for_scr[] = {6, 0x0C, 0, 0, 0, 0, 0, 0};  // PTS+SCR need 12
  EXPECT_EQ(parse_uvc_header(no_room_for_scr).error().code(), core::ErrorCode::corrupt_data);
}

struct Assembly : ::testing::Test {
  void SetUp() override {
    config.width = 8;
    config.height = 4;
    config.fps = 30;
    ASSERT_TRUE(pool.init(3, config.frame_bytes(), "depth").ok());
  }
  std::vector<std::uint8_t> payload(bool fid, std::uint32_t pts, std::uint16_t depth, std::uint8_t extra = 0) {
    std::vector<std::uint8_t> p(12 + config.frame_bytes(), 0);
    p[0] = 12;
    p[1] = static_cast<std::uint8_t>(0x80 | 0x08 | 0x04 | 0x02 | (fid ? 1 : 0) | extra);
    std::memcpy(&p[2], &pts, 4);
    for (std::size_t i = 0; i < config.frame_bytes() / 2; ++i) {
      p[12 + 2 * i] = static_cast<std::uint8_t>(depth);
      p[13 + 2 * i] = static_cast<std::uint8_t>(depth >> 8);
    }
    return p;
  }
  DepthStreamConfig config;
  core::BufferPool pool;
};

TEST_F(Assembly, GoodFrameIsPublishedWithPixelsAndPtsTime) {
  DepthFrameAssembler a(config, pool);
  ASSERT_TRUE(a.pool_fits());
  const core::Timestamp t0 = core::Timestamp{} + 5_s;
  a.on_payload(payload(false, 1'000'000, 2000), t0);
  a.on_payload(payload(true, 1'033'333, 2001), t0 + 33333_us);
  DepthFrame f;
  ASSERT_TRUE(a.frames().try_pop(f));
  EXPECT_EQ(f.width, 8);
  EXPECT_EQ(f.height, 4);
  EXPECT_TRUE(f.from_pts);
  EXPECT_EQ(f.pts, 1'000'000u);
  EXPECT_LE(f.capture, t0);
  const auto bytes = pool.data(f.buffer);
  ASSERT_GE(bytes.size(), config.frame_bytes());
  std::uint16_t z;
  std::memcpy(&z, bytes.data() + 2 * 17, 2);
  EXPECT_EQ(z, 2000);
  EXPECT_TRUE(pool.release(f.buffer));
  ASSERT_TRUE(a.frames().try_pop(f));
  EXPECT_EQ(f.sequence, 1u);
  EXPECT_GT(f.capture, t0);
  EXPECT_TRUE(pool.release(f.buffer));
  EXPECT_EQ(a.counters().frames, 2u);
  EXPECT_EQ(a.counters().lost_frames, 0u);
}

TEST_F(Assembly, ShortOversizeAndErrorFramesAreDroppedAndCounted) {
  DepthFrameAssembler a(config, pool);
  auto p = payload(false, 0, 1);
  a.on_payload(std::span<const std::uint8_t>(p.data(), p.size() - 1), {});
  p = payload(true, 33333, 1);
  p.push_back(0);
  a.on_payload(p, {});
  a.on_payload(payload(false, 66666, 1, 0x40), {});
  const std::uint8_t garbage[] = {40, 0};
  a.on_payload(garbage, {});
  EXPECT_EQ(a.counters().short_frames, 1u);
  EXPECT_EQ(a.counters().oversize_frames, 1u);
  EXPECT_EQ(a.counters().error_frames, 1u);
  EXPECT_EQ(a.counters().bad_headers, 1u);
  EXPECT_EQ(a.counters().frames, 0u);
  EXPECT_EQ(a.counters().lost_frames, 0u);
  EXPECT_EQ(pool.in_use(), 0u);
}

TEST_F(Assembly, LostFrameDetectedByFidAndByPtsGap) {
  DepthFrameAssembler a(config, pool);
  DepthFrame f;
  // FID did not toggle, no PTS: one frame (an odd number) was lost.
  auto p0 = payload(false, 0, 1);
  p0[1] &= static_cast<std::uint8_t>(~0x04);
  auto p1 = p0;
  a.on_payload(p0, {});
  a.on_payload(p1, {});
  EXPECT_EQ(a.counters().fid_repeats, 1u);
  EXPECT_EQ(a.counters().lost_frames, 1u);
  while (a.frames().try_pop(f)) EXPECT_TRUE(pool.release(f.buffer));
  // With PTS: FID toggles normally (two frames lost) but the PTS gap is three periods.
  a.reset();
  a.on_payload(payload(false, 100'000, 1), {});
  a.on_payload(payload(true, 200'000, 1), {});  // 3 periods later
  EXPECT_EQ(a.counters().lost_frames, 3u);
  ASSERT_TRUE(a.frames().try_pop(f));
  EXPECT_TRUE(pool.release(f.buffer));
  ASSERT_TRUE(a.frames().try_pop(f));
  EXPECT_EQ(f.lost_before, 2u);
  EXPECT_TRUE(pool.release(f.buffer));
}

TEST_F(Assembly, PoolExhaustionDropsWithoutLeaking) {
  DepthFrameAssembler a(config, pool);
  for (int i = 0; i < 5; ++i) a.on_payload(payload(i & 1, static_cast<std::uint32_t>(i * 33333), 1), {});
  EXPECT_EQ(a.counters().frames, 3u);
  EXPECT_EQ(a.counters().pool_exhausted, 2u);
  DepthFrame f;
  while (a.frames().try_pop(f)) EXPECT_TRUE(pool.release(f.buffer));
  EXPECT_EQ(pool.in_use(), 0u);
}

}  // namespace
}  // namespace strata::drivers::d435i
