// McapReader::seek/next: a time-ordered merge over the chunks that overlap the range, loading
// each chunk only when its first message could be next.
#include <algorithm>

#include "reader_impl.hpp"

namespace strata::core::mcap {

using detail::to_time;

// Sources are recycled through `spare` with their buffers, so that reading a long log settles into
// reusing the same memory (a replay's steady state allocates nothing once the largest chunk was seen).
void McapReader::Impl::load_source(const ChunkInfo& chunk) {
  Source src;
  if (!spare.empty()) {
    src = std::move(spare.back());
    spare.pop_back();
  }
  src.entries.clear();
  src.pos = 0;
  src.loose = false;
  if (!load_chunk(chunk.offset, chunk.length, src.bytes)) {
    spare.push_back(std::move(src));
    return;
  }
  walk_chunk(src.bytes, chunk.offset, [&](const detail::RecordView& rec) {
    if (rec.opcode != static_cast<std::uint8_t>(Opcode::message)) return;
    detail::MessageFields m;
    if (!detail::parse_message(rec.content, m)) return;
    if (m.log_time < seek_start || m.log_time > seek_end || !wanted(m.channel_id)) return;
    src.entries.push_back({m.log_time, chunk.offset, rec.offset + kRecordPrefixBytes, rec.content.size()});
  });
  // By time, then file position: stable without stable_sort's buffer.
  std::sort(src.entries.begin(), src.entries.end(), [](const Entry& a, const Entry& b) {
    return a.log_time < b.log_time || (a.log_time == b.log_time && a.offset < b.offset);
  });
  active.push_back(std::move(src));
}

void McapReader::seek(Timestamp start, Timestamp end, std::span<const std::uint16_t> channel_ids) {
  Impl& m = *impl_;
  for (Impl::Source& s : m.active) m.spare.push_back(std::move(s));
  m.active.clear();
  m.seek_start = start.ns < 0 ? 0 : static_cast<std::uint64_t>(start.ns);
  m.seek_end = end.ns < 0 ? 0 : static_cast<std::uint64_t>(end.ns);
  m.filter.assign(channel_ids.begin(), channel_ids.end());
  m.pending.clear();
  m.next_pending = 0;
  for (std::size_t i = 0; i < m.chunks.size(); ++i) {
    const ChunkInfo& c = m.chunks[i];
    if (static_cast<std::uint64_t>(c.message_end.ns) < m.seek_start || static_cast<std::uint64_t>(c.message_start.ns) > m.seek_end)
      continue;
    bool has_wanted = c.channel_ids.empty() || m.filter.empty();
    for (std::uint16_t id : c.channel_ids) has_wanted = has_wanted || m.wanted(id);
    if (has_wanted) m.pending.push_back(i);
  }
  std::stable_sort(m.pending.begin(), m.pending.end(), [&m](std::size_t a, std::size_t b) {
    return m.chunks[a].message_start < m.chunks[b].message_start;
  });
  Impl::Source loose;
  loose.loose = true;
  for (const Impl::Loose& l : m.loose)
    if (l.log_time >= m.seek_start && l.log_time <= m.seek_end && m.wanted(l.channel_id))
      loose.entries.push_back({l.log_time, l.offset, l.offset, l.length});
  std::stable_sort(loose.entries.begin(), loose.entries.end(),
                   [](const Impl::Entry& a, const Impl::Entry& b) { return a.log_time < b.log_time; });
  if (!loose.entries.empty()) m.active.push_back(std::move(loose));
  // Room for the chunks that overlap in time (usually a few) without growing while reading, and
  // spare sources sized for the largest chunk (a message record takes at least kMinMessageRecordBytes).
  constexpr std::size_t kPresized = 4;
  constexpr std::size_t kMinMessageRecordBytes = 31;
  m.active.reserve(std::min<std::size_t>(m.pending.size() + 1, 64));
  m.spare.reserve(m.spare.size() + kPresized + 8);
  std::uint64_t largest = 0, largest_record = 0;
  for (std::size_t i : m.pending) {
    largest = std::max(largest, m.chunks[i].uncompressed_size);
    largest_record = std::max(largest_record, m.chunks[i].length);
  }
  if (largest > m.opt.max_chunk_bytes) largest = m.opt.max_chunk_bytes;
  if (largest_record > m.opt.max_chunk_bytes + (m.opt.max_chunk_bytes >> 3) + 4096) largest_record = 0;
  m.record_buf.reserve(static_cast<std::size_t>(largest_record));
  while (m.spare.size() < kPresized && largest > 0) m.spare.emplace_back();
  for (Impl::Source& s : m.spare) {
    s.bytes.reserve(static_cast<std::size_t>(largest));
    s.entries.reserve(static_cast<std::size_t>(largest / kMinMessageRecordBytes + 1));
  }
}

bool McapReader::next(MessageView& out) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < m.active.size();) {  // drop sources the previous call used up
    if (m.active[i].pos == m.active[i].entries.size()) {
      m.spare.push_back(std::move(m.active[i]));
      m.active.erase(m.active.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  for (;;) {
    Impl::Source* best = nullptr;
    for (Impl::Source& s : m.active) {
      if (s.pos == s.entries.size()) continue;
      const Impl::Entry& e = s.entries[s.pos];
      if (best == nullptr) {
        best = &s;
        continue;
      }
      const Impl::Entry& b = best->entries[best->pos];
      if (e.log_time < b.log_time || (e.log_time == b.log_time && e.order < b.order)) best = &s;
    }
    if (m.next_pending < m.pending.size()) {
      const ChunkInfo& c = m.chunks[m.pending[m.next_pending]];
      if (best == nullptr || static_cast<std::uint64_t>(c.message_start.ns) <= best->entries[best->pos].log_time) {
        ++m.next_pending;
        m.load_source(c);
        continue;
      }
    }
    if (best == nullptr) return false;
    const Impl::Entry e = best->entries[best->pos++];
    std::span<const std::uint8_t> content;
    if (best->loose) {
      if (!m.read(e.offset, e.length, m.loose_buf).ok()) continue;
      content = m.loose_buf;
    } else {
      content = std::span<const std::uint8_t>(best->bytes).subspan(static_cast<std::size_t>(e.offset),
                                                                   static_cast<std::size_t>(e.length));
    }
    detail::MessageFields f;
    if (!detail::parse_message(content, f)) continue;
    const ChannelInfo* ch = channel(f.channel_id);
    if (ch == nullptr) {
      if (m.reported_channels.insert(f.channel_id).second)
        m.add_damage(e.order, DamageKind::unknown_channel,
                     "message on channel " + std::to_string(f.channel_id) + " that no Channel record defines; skipped");
      continue;
    }
    out.channel = ch;
    out.schema = ch->schema_id == 0 ? nullptr : schema(ch->schema_id);
    out.sequence = f.sequence;
    out.log_time = to_time(f.log_time);
    out.publish_time = to_time(f.publish_time);
    out.data = f.data;
    return true;
  }
}

}  // namespace strata::core::mcap
