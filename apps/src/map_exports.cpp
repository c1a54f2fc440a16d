#include "strata/apps/map_exports.hpp"

#include "strata/apps/progress_bar.hpp"
#include "strata/mapper/export/geotiff_export.hpp"
#include "strata/mapper/export/las_export.hpp"
#include "strata/mapper/map_export.hpp"

namespace strata::apps {

namespace {

// Runs one export under a progress bar; prints its report line, or returns its error.
template <typename Fn, typename Print>
core::InitStatus run(const char* what, Fn&& export_fn, Print&& print) {
  auto report = [&] {
    ProgressBar bar(what);  // drawn only on a terminal; finished when it goes out of scope
    return export_fn([&](std::size_t done, std::size_t total) { bar.update(static_cast<double>(done) / static_cast<double>(total)); });
  }();
  if (!report.ok()) return report.error();
  print(report.value());
  return core::Ok{};
}

void print_map_report(std::FILE* out, const char* what, const mapper::ExportReport& r) {
  std::fprintf(out, "%s: %zu tiles (%zu damaged, exported as unknown)", what, r.tiles, r.tiles_damaged);
  if (r.width_px > 0) {
    std::fprintf(out, ", %zu x %zu px, %zu occupied, %zu free cells", r.width_px, r.height_px, r.occupied_cells, r.free_cells);
  }
  if (r.points > 0) std::fprintf(out, ", %zu points", r.points);
  std::fprintf(out, "\n");
}

void print_las_report(std::FILE* out, const char* what, const mapper::LasReport& r) {
  std::fprintf(out, "%s: %zu tiles (%zu damaged, left out), %zu points in %s\n", what, r.tiles, r.tiles_damaged, r.points,
               r.epsg != 0 ? ("EPSG:" + std::to_string(r.epsg)).c_str() : "the map frame (no CRS)");
}

void print_mesh_report(std::FILE* out, const char* what, const mapper::MeshReport& r) {
  std::fprintf(out, "%s: %zu tiles (%zu damaged, left as holes), %zu vertices, %zu triangles, vertical error %.3f m (tolerance %.3f m%s)",
               what, r.tiles, r.tiles_damaged, r.vertices, r.triangles, r.height_error_m, r.max_height_error_m,
               r.reached_tolerance ? "" : ", not reached: vertex limit");
  if (r.uncovered_cells > 0) std::fprintf(out, ", %zu isolated observed cells left out", r.uncovered_cells);
  if (r.texture_width_px > 0) {
    std::fprintf(out, ", texture %d x %d px (%d cell%s a pixel)", r.texture_width_px, r.texture_height_px, r.cells_per_texel,
                 r.cells_per_texel == 1 ? "" : "s");
  } else {
    std::fprintf(out, ", no texture (no GDAL)");
  }
  std::fprintf(out, ", origin %.0f %.0f %.0f in %s\n", r.origin_m[0], r.origin_m[1], r.origin_m[2],
               r.epsg != 0 ? ("EPSG:" + std::to_string(r.epsg)).c_str() : "the map frame");
}

void print_geotiff_report(std::FILE* out, const char* what, const mapper::GeoTiffReport& r) {
  std::fprintf(out, "%s: %zu tiles (%zu damaged, exported as nodata), %zu x %zu px in EPSG:%d, %zu with data\n", what, r.tiles,
               r.tiles_damaged, r.width_px, r.height_px, r.epsg, r.valid_px);
}

void print_web_report(std::FILE* out, const char* what, const mapper::WebTilesReport& r) {
  std::fprintf(out, "%s: %zu tiles (%zu damaged, left transparent), zoom %d-%d, %zu web tiles\n", what, r.tiles, r.tiles_damaged,
               r.min_zoom, r.max_zoom, r.tiles_written);
}

}  // namespace

const char* map_layer_names() { return "occupancy, dsm, las, mesh, dsm-tif, ortho-tif, xyz, mbtiles"; }

bool add_map_layers(const std::vector<std::string>& names, MapLayers& l, std::string& unknown) {
  for (const std::string& layer : names) {
    bool* flag = layer == "occupancy"   ? &l.occupancy
                 : layer == "dsm"       ? &l.dsm
                 : layer == "las"       ? &l.las
                 : layer == "mesh"      ? &l.mesh
                 : layer == "dsm-tif"   ? &l.dsm_tif
                 : layer == "ortho-tif" ? &l.ortho_tif
                 : layer == "xyz"       ? &l.xyz
                 : layer == "mbtiles"   ? &l.mbtiles
                                        : nullptr;
    if (flag == nullptr) {
      unknown = layer;
      return false;
    }
    *flag = true;
  }
  return true;
}

MapLayers default_map_layers(const mapper::TileStore& store, std::FILE* out) {
  MapLayers l;
  l.occupancy = l.dsm = l.las = l.mesh = true;
  if (!mapper::mesh_texture_available()) std::fprintf(out, "this build has no GDAL: the mesh is written without texture\n");
  if (!store.georeference()) {
    std::fprintf(out, "map %s has no geodetic anchor: dsm-tif, ortho-tif, xyz and mbtiles skipped (local frame only)\n",
                 store.directory().c_str());
    return l;
  }
  l.dsm_tif = l.ortho_tif = mapper::geotiff_export_available();
  l.xyz = mapper::web_tiles_export_available();
  l.mbtiles = mapper::mbtiles_export_available();
  if (!l.dsm_tif) std::fprintf(out, "this build has no GDAL: dsm-tif, ortho-tif and xyz skipped\n");
  if (!l.mbtiles) std::fprintf(out, "this build has no GDAL or no SQLite: mbtiles skipped\n");
  return l;
}

std::vector<std::string> export_map_layers(mapper::TileStore& map, const std::filesystem::path& dir, const MapLayers& layers,
                                           const MapExportOptions& options, std::FILE* out, MapExportSummary* summary) {
  MapExportSummary unused;
  MapExportSummary& sum = summary != nullptr ? *summary : unused;
  sum.pixel_area_m2 = map.geometry().resolution_m * map.geometry().resolution_m;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return {"export " + dir.string() + ": cannot create: " + ec.message()};
  using Progress = mapper::ExportProgress;
  auto map_print = [out](const char* what) { return [out, what](const mapper::ExportReport& r) { print_map_report(out, what, r); }; };
  auto las_print = [out](const char* what) { return [out, what](const mapper::LasReport& r) { print_las_report(out, what, r); }; };
  auto mesh_print = [out](const char* what) { return [out, what](const mapper::MeshReport& r) { print_mesh_report(out, what, r); }; };
  auto tif_print = [out](const char* what) { return [out, what](const mapper::GeoTiffReport& r) { print_geotiff_report(out, what, r); }; };
  auto web_print = [out](const char* what) { return [out, what](const mapper::WebTilesReport& r) { print_web_report(out, what, r); }; };
  // Every wanted layer is tried: one that cannot be made does not stop the others.
  std::vector<std::string> failures;
  const auto step = [&](bool wanted, auto&& export_and_print) {
    if (!wanted) return;
    const core::InitStatus done = export_and_print();
    if (!done.ok()) failures.push_back(done.error().message);
  };
  step(layers.occupancy, [&] {
    return run("occupancy", [&](const Progress& p) { return mapper::export_occupancy(map, dir / "occupancy", p); }, map_print("occupancy"));
  });
  step(layers.dsm, [&] { return run("dsm", [&](const Progress& p) { return mapper::export_dsm_ply(map, dir / "dsm.ply", p); }, map_print("dsm")); });
  step(layers.las, [&] { return run("las", [&](const Progress& p) { return mapper::export_dsm_las(map, dir / "points.las", p); }, las_print("las")); });
  step(layers.mesh, [&] {
    return run("mesh", [&](const Progress& p) { return mapper::export_mesh(map, dir / "mesh.obj", options.mesh, p); },
               [&](const mapper::MeshReport& r) {
                 sum.mesh_vertices = r.vertices;
                 sum.mesh_triangles = r.triangles;
                 sum.mesh_view_textured = r.view_textured_triangles;
                 sum.mesh_views = r.views_used;
                 mesh_print("mesh")(r);
               });
  });
  step(layers.dsm_tif, [&] {
    return run("dsm-tif", [&](const Progress& p) { return mapper::export_dsm_geotiff(map, dir / "dsm.tif", p); },
               [&](const mapper::GeoTiffReport& r) {
                 sum.dsm_valid_px = r.valid_px;
                 tif_print("dsm-tif")(r);
               });
  });
  step(layers.ortho_tif, [&] {
    return run("ortho-tif", [&](const Progress& p) { return mapper::export_ortho_geotiff(map, dir / "ortho.tif", p); },
               [&](const mapper::GeoTiffReport& r) {
                 sum.ortho_valid_px = r.valid_px;
                 tif_print("ortho-tif")(r);
               });
  });
  step(layers.xyz, [&] {
    return run("xyz", [&](const Progress& p) { return mapper::export_xyz_tiles(map, dir / "tiles", options.web, p); }, web_print("xyz"));
  });
  step(layers.mbtiles, [&] {
    return run("mbtiles", [&](const Progress& p) { return mapper::export_mbtiles(map, dir / "ortho.mbtiles", options.web, p); },
               web_print("mbtiles"));
  });
  // Damaged tiles were exported as unknown or nodata; say which and why.
  const auto& events = map.events();
  for (std::size_t k = 0; k < events.size(); ++k) std::fprintf(stderr, "export: warning: %s\n", map.describe(events[k]).c_str());
  return failures;
}

}  // namespace strata::apps
