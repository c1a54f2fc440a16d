// The `record:` section of the daemon configuration.
#include <gtest/gtest.h>

#include "strata/apps/config.hpp"

namespace strata::apps {
namespace {

std::string error_of(const std::string& yaml) {
  const auto r = parse_config(yaml, "rec.yaml");
  return r.ok() ? std::string("(no error)") : r.error().message;
}

TEST(RecordConfig, OffUnlessGiven) {
  const auto r = parse_config("output_dir: out\n", "rec.yaml");
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.value().record.enabled());
}

TEST(RecordConfig, ParsesEveryKeyAndResolvesAgainstOutputDir) {
  const auto r = parse_config("output_dir: /data/run\nrecord: {path: flight.mcap, compression: lz4, chunk_bytes: 65536}\n",
                              "rec.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const RecordConfig& c = r.value().record;
  EXPECT_TRUE(c.enabled());
  EXPECT_EQ(c.path, "/data/run/flight.mcap");
  EXPECT_EQ(c.compression, core::mcap::Compression::lz4);
  EXPECT_EQ(c.chunk_bytes, 65536u);
}

TEST(RecordConfig, AbsolutePathAndDefaults) {
  const auto r = parse_config("output_dir: out\nrecord:\n  path: /logs/a.mcap\n", "rec.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().record.path, "/logs/a.mcap");
  EXPECT_EQ(r.value().record.compression, core::mcap::Compression::zstd);
  EXPECT_EQ(r.value().record.chunk_bytes, 1u << 20);
  const auto none = parse_config("output_dir: out\nrecord: {path: a.mcap, compression: none}\n", "rec.yaml");
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none.value().record.compression, core::mcap::Compression::none);
}

TEST(RecordConfig, EveryBadKeyNamesFileKeyAndLine) {
  EXPECT_EQ(error_of("output_dir: o\nrecord:\n  path: a.mcap\n  compresion: zstd\n"),
            "config rec.yaml: record.compresion: unknown key (known here: path, compression, chunk_bytes, device_io) (line 4)");
  EXPECT_EQ(error_of("output_dir: o\nrecord:\n  compression: zstd\n"),
            "config rec.yaml: record.path: missing (the MCAP log to write, relative to output_dir or absolute) (line 3)");
  EXPECT_EQ(error_of("output_dir: o\nrecord: {path: a.mcap, compression: gzip}\n"),
            "config rec.yaml: record.compression: must be 'zstd', 'lz4' or 'none', got 'gzip' (line 2)");
  EXPECT_EQ(error_of("output_dir: o\nrecord: {path: a.mcap, compression: ''}\n"),
            "config rec.yaml: record.compression: must be 'zstd', 'lz4' or 'none', got '' (line 2)");
  EXPECT_EQ(error_of("output_dir: o\nrecord:\n  path: a.mcap\n  chunk_bytes: big\n"),
            "config rec.yaml: record.chunk_bytes: expected a whole number, got 'big' (line 4)");
  EXPECT_EQ(error_of("output_dir: o\nrecord:\n  path: a.mcap\n  chunk_bytes: 100\n"),
            "config rec.yaml: record.chunk_bytes: must be between 4096 and 67108864, got 100 (line 4)");
  EXPECT_EQ(error_of("output_dir: o\nrecord: {path: [a, b]}\n"), "config rec.yaml: record.path: expected a string (line 2)");
  EXPECT_EQ(error_of("output_dir: o\nrecord: a.mcap\n"),
            "config rec.yaml: record: expected a mapping with at least 'path' (e.g. record: {path: run.mcap}) (line 2)");
  EXPECT_EQ(error_of("output_dir: o\nrecrd: {path: a.mcap}\n"),
            "config rec.yaml: recrd: unknown key (known here: backend, output_dir, run, health, scheduler, devices, "
            "record, replay, sim, navigation, mapping) (line 2)");
}

}  // namespace
}  // namespace strata::apps
