#pragma once
// The on-disk home of tiles that left memory: one file per tile under <map dir>/tiles/, written
// crash-safe (a temporary file, fsync, rename, fsync of the directory), so a power cut leaves each
// tile either as it was last flushed or as before, never half-written. Each file carries its tile
// key, the map geometry, the sizes and a CRC-32 of header and payload (zstd-compressed tile bytes);
// a file that fails any check is reported, counted, renamed to *.damaged (kept for inspection, not
// overwritten) and the tile starts empty: garbage is never loaded.
//
// The map directory also holds map.txt, the geometry the tiles were written with and, optionally, the
// geodetic anchor of the map frame (with the UTM zone it implies); opening a directory written with
// another resolution or anchor is an error, not a silent mix. A map without an anchor is local-only. write() and read() run on the tile
// I/O task, never on a sensor's: they block on the disk. They allocate nothing after open().
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/ring_buffer.hpp"
#include "strata/core/status.hpp"
#include "strata/mapper/geodetic_anchor.hpp"
#include "strata/mapper/grid_geometry.hpp"
#include "strata/mapper/tile.hpp"

namespace strata::mapper {

enum class TileStoreEventKind : std::uint8_t {
  write_failed,     // the OS refused a write, fsync or rename (errno kept)
  read_failed,      // the OS refused to read a file that exists
  bad_header,       // wrong magic, version or header CRC
  wrong_key,        // the file holds another tile than its name says
  wrong_geometry,   // written with another tile size or resolution
  truncated,        // shorter than its header says
  bad_payload_crc,  // the payload does not match its CRC
  bad_payload,      // the payload does not decompress to exactly one tile
};
const char* to_string(TileStoreEventKind kind);

struct TileStoreEvent {
  TileStoreEventKind kind = TileStoreEventKind::read_failed;
  TileKey key;
  int sys_errno = 0;
};

struct TileStoreCounters {
  std::uint64_t tiles_written = 0;
  std::uint64_t bytes_written = 0;
  std::uint64_t tiles_read = 0;
  std::uint64_t tiles_absent = 0;   // asked for, never stored: a new tile
  std::uint64_t tiles_damaged = 0;  // reported and skipped
  std::uint64_t write_failures = 0;
};

enum class TileLoad : std::uint8_t { loaded, absent, damaged };

class TileStore {
 public:
  // Creates dir (and dir/tiles) with its map.txt, or opens an existing one whose map.txt must match
  // geometry and anchor (both present with the same values, or both absent). Leftover *.tmp files from
  // an interrupted write are removed (their tile's last complete version is still in place).
  static core::InitResult<std::unique_ptr<TileStore>> open(const std::filesystem::path& dir, const GridGeometry& geometry,
                                                           const std::optional<GeodeticAnchor>& anchor = std::nullopt);
  // Opens a map directory with the geometry and anchor its map.txt records (exports, inspection).
  static core::InitResult<std::unique_ptr<TileStore>> open_existing(const std::filesystem::path& dir);
  ~TileStore();
  TileStore(const TileStore&) = delete;
  TileStore& operator=(const TileStore&) = delete;

  core::Status write(TileKey key, const Tile& tile);
  // On absent or damaged, `tile` is cleared.
  TileLoad read(TileKey key, Tile& tile);
  bool contains(TileKey key) const;
  // Every tile file in the store, sorted by (iy, ix). Start-up and export only: it allocates.
  std::vector<TileKey> list_tiles() const;

  const TileStoreCounters& counters() const { return counters_; }
  // The most recent problems, oldest first (a bounded history: older ones are only counted).
  const core::RingBuffer<TileStoreEvent, 32>& events() const { return events_; }
  std::uint64_t events_total() const { return events_total_; }
  // "tile store <dir>: tile (ix, iy) <file>: <what>"
  std::string describe(const TileStoreEvent& event) const;
  const std::filesystem::path& directory() const { return dir_; }
  const GridGeometry& geometry() const { return geometry_; }
  // Empty for a local-only map.
  const std::optional<MapGeoreference>& georeference() const { return georeference_; }
  std::filesystem::path tile_path(TileKey key) const;

 private:
  struct Buffers;
  TileStore(std::filesystem::path dir, const GridGeometry& geometry, const std::optional<MapGeoreference>& georeference,
            std::unique_ptr<Buffers> buffers);
  void report(TileStoreEventKind kind, TileKey key, int sys_errno);
  void format_path(TileKey key, const char* suffix, char* out, std::size_t capacity) const;
  TileLoad damaged(TileKey key, TileStoreEventKind kind, const char* path, Tile& tile);

  std::filesystem::path dir_;
  std::string tiles_dir_;  // dir/tiles, formatted once
  GridGeometry geometry_;
  std::optional<MapGeoreference> georeference_;
  std::unique_ptr<Buffers> buffers_;
  TileStoreCounters counters_;
  core::RingBuffer<TileStoreEvent, 32> events_;
  std::uint64_t events_total_ = 0;
};

}  // namespace strata::mapper
