#pragma once
// McapReader's state, shared by its three parts: reader.cpp (open, chunk loading, accessors),
// reader_scan.cpp (summary and linear recovery scan) and reader_cursor.cpp (seek and next).
#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "strata/core/mcap/chunk_codec.hpp"
#include "record_parse.hpp"
#include "strata/core/mcap/reader.hpp"

namespace strata::core::mcap {
namespace detail {

// Schema and Channel records larger than this are treated as damage, not allocated.
inline constexpr std::uint64_t kMaxDefinitionRecordBytes = 16u << 20;

inline std::string hex32(std::uint32_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x00000000";
  for (int i = 0; i < 8; ++i) s[static_cast<std::size_t>(9 - i)] = digits[(v >> (4 * i)) & 0xFu];
  return s;
}

inline std::string opcode_text(std::uint8_t op) { return "opcode 0x" + hex32(op).substr(8); }

inline bool is_known_opcode(std::uint8_t op) { return op >= 0x01 && op <= 0x0F; }

inline Timestamp to_time(std::uint64_t ns) { return Timestamp::from_ns(static_cast<std::int64_t>(ns)); }

}  // namespace detail

struct McapReader::Impl {
  struct Loose {
    std::uint64_t log_time = 0;
    std::uint64_t offset = 0;  // of the record's content in the file
    std::uint64_t length = 0;
    std::uint16_t channel_id = 0;
  };
  struct Entry {
    std::uint64_t log_time = 0;
    std::uint64_t order = 0;   // file position of the chunk (or loose record): ties keep file order
    std::uint64_t offset = 0;  // of the message record's content in `bytes` (file offset for loose)
    std::uint64_t length = 0;
  };
  struct Source {
    std::vector<std::uint8_t> bytes;
    std::vector<Entry> entries;
    std::size_t pos = 0;
    bool loose = false;
  };

  std::unique_ptr<ByteSource> source;
  std::string name;
  ReaderOptions opt;
  bool indexed = false;
  std::vector<SchemaInfo> schemas;
  std::vector<ChannelInfo> channels;
  std::unordered_map<std::uint16_t, std::size_t> schema_at;
  std::unordered_map<std::uint16_t, std::size_t> channel_at;
  std::vector<ChunkInfo> chunks;
  std::vector<Loose> loose;
  std::uint64_t message_count = 0;
  std::unordered_map<std::uint16_t, std::uint64_t> channel_counts;
  std::uint64_t start_ns = 0;
  std::uint64_t end_ns = 0;
  std::vector<Damage> damage;
  std::unordered_set<std::uint64_t> damaged_chunks;        // offsets already reported
  std::unordered_set<std::uint16_t> reported_channels;     // unknown channel ids already reported
  ChunkDecompressor decompressor;
  std::vector<std::uint8_t> record_buf;

  // Cursor state.
  std::vector<Source> active;
  std::vector<Source> spare;  // used-up sources, their buffers kept for the next chunk
  std::vector<std::size_t> pending;  // chunk indices by message_start
  std::size_t next_pending = 0;
  std::uint64_t seek_start = 0;
  std::uint64_t seek_end = 0;
  std::vector<std::uint16_t> filter;
  std::vector<std::uint8_t> loose_buf;

  void add_damage(std::uint64_t offset, DamageKind kind, std::string detail) {
    damage.push_back({offset, kind, std::move(detail)});
  }
  void add_chunk_damage(std::uint64_t offset, DamageKind kind, std::string detail) {
    if (damaged_chunks.insert(offset).second) add_damage(offset, kind, std::move(detail));
  }
  void add_schema(SchemaInfo&& s) {
    if (s.id == 0 || schema_at.count(s.id) != 0) return;  // id 0 is invalid; the first definition wins
    schema_at.emplace(s.id, schemas.size());
    schemas.push_back(std::move(s));
  }
  void add_channel(ChannelInfo&& c) {
    if (channel_at.count(c.id) != 0) return;
    channel_at.emplace(c.id, channels.size());
    channels.push_back(std::move(c));
  }
  bool wanted(std::uint16_t channel_id) const {
    return filter.empty() || std::find(filter.begin(), filter.end(), channel_id) != filter.end();
  }

  Status read(std::uint64_t offset, std::uint64_t length, std::vector<std::uint8_t>& out) {
    out.resize(static_cast<std::size_t>(length));
    return source->read_at(offset, out);
  }

  bool open_indexed();
  void scan();
  bool load_chunk(std::uint64_t offset, std::uint64_t length, std::vector<std::uint8_t>& records);
  template <typename OnRecord>
  void walk_chunk(std::span<const std::uint8_t> records, std::uint64_t chunk_offset, OnRecord&& on_record);
  void load_source(const ChunkInfo& chunk);
};

template <typename OnRecord>
void McapReader::Impl::walk_chunk(std::span<const std::uint8_t> records, std::uint64_t chunk_offset,
                                  OnRecord&& on_record) {
  std::uint64_t pos = 0;
  detail::RecordView rec;
  for (;;) {
    const detail::NextRecord n = detail::next_record(records, pos, rec);
    if (n == detail::NextRecord::end) return;
    if (n == detail::NextRecord::truncated) {
      add_chunk_damage(chunk_offset, DamageKind::malformed_record,
                       "chunk records break off at inner offset " + std::to_string(pos) + "; the rest is lost");
      return;
    }
    on_record(rec);
  }
}

}  // namespace strata::core::mcap
