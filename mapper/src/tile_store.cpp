#include "strata/mapper/tile_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "strata/core/mcap/chunk_codec.hpp"
#include "strata/core/mcap/crc32.hpp"

namespace strata::mapper {

namespace {

constexpr char kMagic[8] = {'S', 'T', 'R', 'A', 'T', 'I', 'L', 'E'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint32_t kCompressionZstd = 1;
constexpr int kZstdLevel = 1;  // tiles are mostly empty or smooth: level 1 already shrinks them 10-100x
constexpr std::size_t kHeaderBytes = 64;
constexpr std::size_t kHeaderCrcOffset = 60;
constexpr std::size_t kPathCapacity = 4096;

// The header, field by field at fixed offsets (no struct padding questions).
struct TileFileHeader {
  std::uint32_t version = kFormatVersion;
  std::uint32_t tile_edge_cells = kTileEdgeCells;
  double resolution_m = 0.0;
  TileKey key;
  std::uint64_t tile_bytes = sizeof(Tile);
  std::uint64_t payload_bytes = 0;
  std::uint32_t payload_crc = 0;
  std::uint32_t compression = kCompressionZstd;
};

template <typename T>
void put(std::uint8_t* at, T v) {
  std::memcpy(at, &v, sizeof v);
}
template <typename T>
T get(const std::uint8_t* at) {
  T v;
  std::memcpy(&v, at, sizeof v);
  return v;
}

void encode_header(const TileFileHeader& h, std::uint8_t* out) {
  std::memset(out, 0, kHeaderBytes);
  std::memcpy(out, kMagic, sizeof kMagic);
  put(out + 8, h.version);
  put(out + 12, h.tile_edge_cells);
  put(out + 16, h.resolution_m);
  put(out + 24, h.key.ix);
  put(out + 28, h.key.iy);
  put(out + 32, h.tile_bytes);
  put(out + 40, h.payload_bytes);
  put(out + 48, h.payload_crc);
  put(out + 52, h.compression);
  put(out + kHeaderCrcOffset, core::mcap::crc32({out, kHeaderCrcOffset}));
}

bool decode_header(const std::uint8_t* in, TileFileHeader& h) {
  if (std::memcmp(in, kMagic, sizeof kMagic) != 0) return false;
  if (get<std::uint32_t>(in + kHeaderCrcOffset) != core::mcap::crc32({in, kHeaderCrcOffset})) return false;
  h.version = get<std::uint32_t>(in + 8);
  h.tile_edge_cells = get<std::uint32_t>(in + 12);
  h.resolution_m = get<double>(in + 16);
  h.key = {get<std::int32_t>(in + 24), get<std::int32_t>(in + 28)};
  h.tile_bytes = get<std::uint64_t>(in + 32);
  h.payload_bytes = get<std::uint64_t>(in + 40);
  h.payload_crc = get<std::uint32_t>(in + 48);
  h.compression = get<std::uint32_t>(in + 52);
  return h.version == kFormatVersion && h.compression == kCompressionZstd;
}

bool write_all(int fd, const std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// Reads exactly n bytes; false on an OS error (errno set) or at end of file (errno 0).
bool read_all(int fd, std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, data, n);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) errno = 0;
    if (r <= 0) return false;
    data += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// The shortest text that reads back as exactly v (the anchor is compared on reopen).
std::string exact(double v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

std::string manifest_text(const GridGeometry& g, const std::optional<MapGeoreference>& geo) {
  char text[160];
  std::snprintf(text, sizeof text, "strata tile map\nformat %u\ntile_edge_cells %d\nresolution_m %.17g\n",
                kFormatVersion, kTileEdgeCells, g.resolution_m);
  std::string manifest = text;
  if (geo) {
    // WGS84, ellipsoidal height; the UTM zone is derived, written so that a reader needs no GeographicLib.
    manifest += "anchor lat_deg " + exact(geo->anchor.latitude_deg) + " lon_deg " + exact(geo->anchor.longitude_deg) +
                " height_m " + exact(geo->anchor.height_m) + "\n";
    manifest += "utm_zone " + std::to_string(geo->utm_zone) + (geo->utm_north ? " north" : " south") + " epsg " +
                std::to_string(geo->epsg()) + "\n";
  }
  return manifest;
}

}  // namespace

const char* to_string(TileStoreEventKind kind) {
  switch (kind) {
    case TileStoreEventKind::write_failed: return "write failed";
    case TileStoreEventKind::read_failed: return "read failed";
    case TileStoreEventKind::bad_header: return "not a tile file of this format (magic, version or header CRC)";
    case TileStoreEventKind::wrong_key: return "holds another tile than its name says";
    case TileStoreEventKind::wrong_geometry: return "written with another tile size or resolution";
    case TileStoreEventKind::truncated: return "truncated";
    case TileStoreEventKind::bad_payload_crc: return "payload CRC mismatch";
    case TileStoreEventKind::bad_payload: return "payload does not decompress to one tile";
  }
  return "unknown";
}

struct TileStore::Buffers {
  std::unique_ptr<core::mcap::ChunkCompressor> compressor;
  core::mcap::ChunkDecompressor decompressor;
  std::vector<std::uint8_t> payload;  // compressBound(sizeof(Tile)) + header
  int dir_fd = -1;                    // dir/tiles, for fsync after a rename
  ~Buffers() {
    if (dir_fd >= 0) ::close(dir_fd);
  }
};

TileStore::TileStore(std::filesystem::path dir, const GridGeometry& geometry, const std::optional<MapGeoreference>& georeference,
                     std::unique_ptr<Buffers> buffers)
    : dir_(std::move(dir)),
      tiles_dir_((dir_ / "tiles").string()),
      geometry_(geometry),
      georeference_(georeference),
      buffers_(std::move(buffers)) {}

TileStore::~TileStore() = default;

core::InitResult<std::unique_ptr<TileStore>> TileStore::open(const std::filesystem::path& dir, const GridGeometry& geometry,
                                                           const std::optional<GeodeticAnchor>& anchor) {
  if (!(geometry.resolution_m > 0.0) || !std::isfinite(geometry.resolution_m)) {
    return core::InitError{core::ErrorCode::config_error, "tile store " + dir.string() + ": resolution must be a positive number"};
  }
  std::optional<MapGeoreference> georeference;
  if (anchor) {
    auto g = georeference_of(*anchor);
    if (!g.ok()) return core::InitError{core::ErrorCode::config_error, "tile store " + dir.string() + ": " + g.error().message};
    georeference = g.value();
  }
  std::error_code ec;
  std::filesystem::create_directories(dir / "tiles", ec);
  if (ec) return core::InitError{core::ErrorCode::io_error, "tile store " + dir.string() + ": cannot create: " + ec.message()};

  const std::filesystem::path manifest = dir / "map.txt";
  const std::string expected = manifest_text(geometry, georeference);
  if (std::filesystem::exists(manifest)) {
    std::ifstream in(manifest);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) return core::InitError{core::ErrorCode::io_error, "tile store " + manifest.string() + ": cannot read"};
    if (text.str() != expected) {
      return core::InitError{core::ErrorCode::config_error,
                             "tile store " + manifest.string() + ": written for another map geometry or anchor (\n" + text.str() +
                                 ") than configured (\n" + expected + "); use another map directory"};
    }
  } else {
    const std::filesystem::path tmp = dir / "map.txt.tmp";
    {
      std::ofstream out(tmp, std::ios::trunc);
      out << expected;
      out.flush();
      if (!out) return core::InitError{core::ErrorCode::io_error, "tile store " + tmp.string() + ": cannot write"};
    }
    std::filesystem::rename(tmp, manifest, ec);
    if (ec) return core::InitError{core::ErrorCode::io_error, "tile store " + manifest.string() + ": cannot create: " + ec.message()};
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir / "tiles", ec)) {
    if (entry.path().extension() == ".tmp") std::filesystem::remove(entry.path(), ec);
  }

  auto buffers = std::make_unique<Buffers>();
  STRATA_TRY(compressor, core::mcap::ChunkCompressor::create(core::mcap::Compression::zstd, kZstdLevel, sizeof(Tile)));
  buffers->compressor = std::move(compressor);
  buffers->payload.resize(kHeaderBytes + buffers->compressor->max_output_bytes());
  buffers->dir_fd = ::open((dir / "tiles").c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (buffers->dir_fd < 0) return core::os_error("tile store " + (dir / "tiles").string(), "open", errno);
  {
    // Warm the decompressor up: its context is created on first use, which must not be mid-flight.
    auto scratch = std::make_unique<Tile>();
    clear_tile(*scratch);
    const auto bytes = std::span(reinterpret_cast<const std::uint8_t*>(scratch.get()), sizeof(Tile));
    auto n = buffers->compressor->compress(bytes, buffers->payload);
    if (!n.ok()) return core::InitError{core::ErrorCode::io_error, "tile store " + dir.string() + ": zstd: " + n.error().what()};
    const core::Status s = buffers->decompressor.decompress(core::mcap::Compression::zstd, std::span(buffers->payload).first(n.value()),
                                                          std::span(reinterpret_cast<std::uint8_t*>(scratch.get()), sizeof(Tile)));
    if (!s.ok()) return core::InitError{core::ErrorCode::io_error, "tile store " + dir.string() + ": zstd: " + s.what()};
  }
  return std::unique_ptr<TileStore>(new TileStore(dir, geometry, georeference, std::move(buffers)));
}

core::InitResult<std::unique_ptr<TileStore>> TileStore::open_existing(const std::filesystem::path& dir) {
  const std::filesystem::path manifest = dir / "map.txt";
  std::ifstream in(manifest);
  if (!in) return core::InitError{core::ErrorCode::not_found, "tile store " + manifest.string() + ": cannot open (not a map directory?)"};
  std::string line;
  GridGeometry geometry{0.0};
  std::optional<GeodeticAnchor> anchor;
  while (std::getline(in, line)) {
    double value = 0.0;
    if (std::sscanf(line.c_str(), "resolution_m %lf", &value) == 1) geometry.resolution_m = value;
    if (line.rfind("anchor", 0) == 0) {
      GeodeticAnchor a;
      int consumed = 0;
      if (std::sscanf(line.c_str(), "anchor lat_deg %lf lon_deg %lf height_m %lf%n", &a.latitude_deg, &a.longitude_deg, &a.height_m,
                      &consumed) != 3 ||
          static_cast<std::size_t>(consumed) != line.size()) {
        return core::InitError{core::ErrorCode::corrupt_data, "tile store " + manifest.string() + ": malformed anchor line '" + line +
                                                                   "' (expected 'anchor lat_deg <deg> lon_deg <deg> height_m <m>')"};
      }
      if (auto g = georeference_of(a); !g.ok()) {
        return core::InitError{core::ErrorCode::corrupt_data, "tile store " + manifest.string() + ": " + g.error().message};
      }
      anchor = a;
    }
  }
  if (!(geometry.resolution_m > 0.0)) {
    return core::InitError{core::ErrorCode::corrupt_data, "tile store " + manifest.string() + ": no valid resolution_m line"};
  }
  return open(dir, geometry, anchor);  // which also checks the rest of map.txt (the UTM line too) against these
}

void TileStore::format_path(TileKey key, const char* suffix, char* out, std::size_t capacity) const {
  std::snprintf(out, capacity, "%s/%" PRId32 "_%" PRId32 ".tile%s", tiles_dir_.c_str(), key.ix, key.iy, suffix);
}

std::filesystem::path TileStore::tile_path(TileKey key) const {
  char path[kPathCapacity];
  format_path(key, "", path, sizeof path);
  return path;
}

bool TileStore::contains(TileKey key) const {
  char path[kPathCapacity];
  format_path(key, "", path, sizeof path);
  struct stat st {};
  return ::stat(path, &st) == 0;
}

std::vector<TileKey> TileStore::list_tiles() const {
  std::vector<TileKey> keys;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(tiles_dir_, ec)) {
    const std::string name = entry.path().filename().string();
    int ix = 0, iy = 0, consumed = 0;
    // "<ix>_<iy>.tile" and nothing after it (not .tmp, not .damaged)
    if (std::sscanf(name.c_str(), "%d_%d.tile%n", &ix, &iy, &consumed) == 2 && static_cast<std::size_t>(consumed) == name.size()) {
      keys.push_back({ix, iy});
    }
  }
  std::sort(keys.begin(), keys.end(), [](TileKey a, TileKey b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; });
  return keys;
}

void TileStore::report(TileStoreEventKind kind, TileKey key, int sys_errno) {
  events_.push({kind, key, sys_errno});
  ++events_total_;
}

std::string TileStore::describe(const TileStoreEvent& e) const {
  std::string text = "tile store " + dir_.string() + ": tile (" + std::to_string(e.key.ix) + ", " +
                     std::to_string(e.key.iy) + ") " + tile_path(e.key).string() + ": " + to_string(e.kind);
  if (e.sys_errno != 0) text += std::string(": ") + std::strerror(e.sys_errno) + " (errno " + std::to_string(e.sys_errno) + ")";
  return text;
}

core::Status TileStore::write(TileKey key, const Tile& tile) {
  std::uint8_t* const file = buffers_->payload.data();
  const auto src = std::span(reinterpret_cast<const std::uint8_t*>(&tile), sizeof(Tile));
  auto n = buffers_->compressor->compress(src, std::span(buffers_->payload).subspan(kHeaderBytes));
  auto fail = [&](int err) {
    ++counters_.write_failures;
    report(TileStoreEventKind::write_failed, key, err);
    return core::Status(core::ErrorCode::io_error, "tile store write failed", err);
  };
  if (!n.ok()) return fail(0);
  TileFileHeader h;
  h.resolution_m = geometry_.resolution_m;
  h.key = key;
  h.payload_bytes = n.value();
  h.payload_crc = core::mcap::crc32({file + kHeaderBytes, n.value()});
  encode_header(h, file);

  char final_path[kPathCapacity];
  char tmp_path[kPathCapacity];
  format_path(key, "", final_path, sizeof final_path);
  format_path(key, ".tmp", tmp_path, sizeof tmp_path);
  const int fd = ::open(tmp_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail(errno);
  const std::size_t total = kHeaderBytes + n.value();
  if (!write_all(fd, file, total) || ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp_path);
    return fail(err);
  }
  if (::close(fd) != 0 || ::rename(tmp_path, final_path) != 0) {
    const int err = errno;
    ::unlink(tmp_path);
    return fail(err);
  }
  // The rename is durable only once the directory is on disk.
  if (::fsync(buffers_->dir_fd) != 0) return fail(errno);
  ++counters_.tiles_written;
  counters_.bytes_written += total;
  return core::Status::success();
}

TileLoad TileStore::damaged(TileKey key, TileStoreEventKind kind, const char* path, Tile& tile) {
  ++counters_.tiles_damaged;
  report(kind, key, 0);
  char kept[kPathCapacity];
  format_path(key, ".damaged", kept, sizeof kept);
  ::rename(path, kept);  // best effort: if it fails, the next flush of this tile replaces the file
  clear_tile(tile);
  return TileLoad::damaged;
}

TileLoad TileStore::read(TileKey key, Tile& tile) {
  char path[kPathCapacity];
  format_path(key, "", path, sizeof path);
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    clear_tile(tile);
    if (err == ENOENT) {
      ++counters_.tiles_absent;
      return TileLoad::absent;
    }
    ++counters_.tiles_damaged;
    report(TileStoreEventKind::read_failed, key, err);
    return TileLoad::damaged;
  }
  std::uint8_t* const file = buffers_->payload.data();
  TileFileHeader h;
  TileStoreEventKind problem = TileStoreEventKind::bad_header;
  bool ok = false;
  if (!read_all(fd, file, kHeaderBytes)) {
    problem = errno != 0 ? TileStoreEventKind::read_failed : TileStoreEventKind::truncated;
  } else if (!decode_header(file, h)) {
    problem = TileStoreEventKind::bad_header;
  } else if (h.key != key) {
    problem = TileStoreEventKind::wrong_key;
  } else if (h.tile_edge_cells != kTileEdgeCells || h.resolution_m != geometry_.resolution_m || h.tile_bytes != sizeof(Tile)) {
    problem = TileStoreEventKind::wrong_geometry;
  } else if (h.payload_bytes > buffers_->payload.size() - kHeaderBytes) {
    problem = TileStoreEventKind::bad_payload;
  } else if (!read_all(fd, file + kHeaderBytes, h.payload_bytes)) {
    problem = errno != 0 ? TileStoreEventKind::read_failed : TileStoreEventKind::truncated;
  } else if (core::mcap::crc32({file + kHeaderBytes, h.payload_bytes}) != h.payload_crc) {
    problem = TileStoreEventKind::bad_payload_crc;
  } else {
    const core::Status s = buffers_->decompressor.decompress(
        core::mcap::Compression::zstd, std::span(buffers_->payload).subspan(kHeaderBytes, h.payload_bytes),
        std::span(reinterpret_cast<std::uint8_t*>(&tile), sizeof(Tile)));
    ok = s.ok();
    problem = TileStoreEventKind::bad_payload;
  }
  ::close(fd);
  if (!ok) return damaged(key, problem, path, tile);
  ++counters_.tiles_read;
  return TileLoad::loaded;
}

}  // namespace strata::mapper
