// export_mbtiles: the pyramid in an MBTiles 1.3 SQLite file, through SQLite's C API (one table pair
// and one transaction do not need a wrapper). Rows are TMS: tile_row = 2^z - 1 - y. Written to
// <file>.part and renamed at the end.
#include <cstdio>
#include <memory>
#include <system_error>

#include <sqlite3.h>

#include "strata/mapper/export/web_tiles_export.hpp"
#include "web_tile_pyramid.hpp"

namespace strata::mapper {

namespace {

struct DatabaseCloser {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};

class MbtilesSink final : public exporting::WebTileSink {
 public:
  MbtilesSink(sqlite3* db, sqlite3_stmt* insert) : db_(db), insert_(insert) {}
  bool write(int zoom, int x, int y, std::span<const std::uint8_t> png, std::string& error) override {
    const int tms_row = (1 << zoom) - 1 - y;
    sqlite3_reset(insert_);
    if (sqlite3_bind_int(insert_, 1, zoom) != SQLITE_OK || sqlite3_bind_int(insert_, 2, x) != SQLITE_OK ||
        sqlite3_bind_int(insert_, 3, tms_row) != SQLITE_OK ||
        sqlite3_bind_blob(insert_, 4, png.data(), static_cast<int>(png.size()), SQLITE_STATIC) != SQLITE_OK ||
        sqlite3_step(insert_) != SQLITE_DONE) {
      error = std::string("sqlite: ") + sqlite3_errmsg(db_);
      return false;
    }
    return true;
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* insert_;
};

}  // namespace

bool mbtiles_export_available() { return true; }

core::InitResult<WebTilesReport> export_mbtiles(TileStore& store, const std::filesystem::path& path, const WebTilesConfig& config,
                                                const ExportProgress& progress) {
  const std::filesystem::path partial = path.string() + ".part";
  std::error_code ec;
  std::filesystem::remove(partial, ec);
  auto fail = [&](const std::string& what) {
    std::filesystem::remove(partial, ec);
    return core::InitError{core::ErrorCode::io_error, "export " + path.string() + ": " + what};
  };
  sqlite3* raw = nullptr;
  const int opened = sqlite3_open_v2(partial.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  std::unique_ptr<sqlite3, DatabaseCloser> db(raw);
  if (opened != SQLITE_OK) return fail(std::string("sqlite: cannot create ") + partial.string() + ": " + sqlite3_errstr(opened));
  auto exec = [&](const char* sql) { return sqlite3_exec(db.get(), sql, nullptr, nullptr, nullptr) == SQLITE_OK; };
  if (!exec("CREATE TABLE metadata (name TEXT, value TEXT);"
            "CREATE TABLE tiles (zoom_level INTEGER, tile_column INTEGER, tile_row INTEGER, tile_data BLOB);"
            "CREATE UNIQUE INDEX tile_index ON tiles (zoom_level, tile_column, tile_row);"
            "BEGIN;")) {
    return fail(std::string("sqlite: ") + sqlite3_errmsg(db.get()));
  }
  sqlite3_stmt* raw_insert = nullptr;
  sqlite3_prepare_v2(db.get(), "INSERT INTO tiles VALUES (?, ?, ?, ?);", -1, &raw_insert, nullptr);
  std::unique_ptr<sqlite3_stmt, StatementFinalizer> insert(raw_insert);
  sqlite3_stmt* raw_meta = nullptr;
  sqlite3_prepare_v2(db.get(), "INSERT INTO metadata VALUES (?, ?);", -1, &raw_meta, nullptr);
  std::unique_ptr<sqlite3_stmt, StatementFinalizer> meta(raw_meta);
  if (!insert || !meta) return fail(std::string("sqlite: ") + sqlite3_errmsg(db.get()));

  MbtilesSink sink(db.get(), insert.get());
  auto report = exporting::render_web_tiles(store, config, sink, path.string(), progress);
  if (!report.ok()) {
    insert.reset();
    meta.reset();
    db.reset();
    std::filesystem::remove(partial, ec);
    return report;
  }
  const WebTilesReport& r = report.value();
  char bounds[160], center[160];
  std::snprintf(bounds, sizeof bounds, "%.9f,%.9f,%.9f,%.9f", r.west_deg, r.south_deg, r.east_deg, r.north_deg);
  std::snprintf(center, sizeof center, "%.9f,%.9f,%d", (r.west_deg + r.east_deg) / 2.0, (r.south_deg + r.north_deg) / 2.0,
                (r.min_zoom + r.max_zoom) / 2);
  const std::pair<const char*, std::string> items[] = {
      {"name", config.name},
      {"format", "png"},
      {"bounds", bounds},
      {"center", center},
      {"minzoom", std::to_string(r.min_zoom)},
      {"maxzoom", std::to_string(r.max_zoom)},
      {"type", "overlay"},
      {"version", "1.3"},
      {"description", "Strata orthophoto, transparent where unobserved"},
  };
  for (const auto& [name, value] : items) {
    sqlite3_reset(meta.get());
    if (sqlite3_bind_text(meta.get(), 1, name, -1, SQLITE_STATIC) != SQLITE_OK ||
        sqlite3_bind_text(meta.get(), 2, value.c_str(), -1, SQLITE_TRANSIENT) != SQLITE_OK || sqlite3_step(meta.get()) != SQLITE_DONE) {
      return fail(std::string("sqlite: ") + sqlite3_errmsg(db.get()));
    }
  }
  if (!exec("COMMIT;")) return fail(std::string("sqlite: ") + sqlite3_errmsg(db.get()));
  insert.reset();
  meta.reset();
  if (sqlite3_close(db.release()) != SQLITE_OK) return fail("sqlite: cannot close");
  std::filesystem::rename(partial, path, ec);
  if (ec) return fail("cannot rename " + partial.string() + ": " + ec.message());
  return report;
}

}  // namespace strata::mapper
