// strata eval map MAPDIR --world field|mine|room [--seed N] [--world-origin LAT,LON,H] [--json FILE]:
// a map directory's DSM and orthophoto accuracy against the seeded simulated world it was flown in
// (apps/map_evaluation.hpp). Exit code 0 on success, 1 when the map cannot be read or the JSON file
// cannot be written, 2 on usage errors.
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "strata/apps/run_summary_json.hpp"
#include "strata/apps/map_evaluation.hpp"
#include "strata/apps/sim_scenario.hpp"

namespace strata::cli {

namespace {

int usage(FILE* out) {
  std::fputs(
      "usage: strata eval map MAPDIR --world field|mine|room [--seed N] [--world-origin LAT,LON,H] [--json FILE]\n"
      "Compares a map directory (tiles + map.txt) with the simulated world it was mapped in, rebuilt from\n"
      "its seed as the daemon builds it (run.seed, default 1):\n"
      "  DSM        every cell with a height against the world's top surface at the cell centre (field: seen\n"
      "             from high above, buildings and trees included; mine, room: the surface under the ceiling\n"
      "             over the cell's height): count, bias, RMSE, 95th percentile of |error|; and the cell at\n"
      "             each check point (field)\n"
      "  ortho      field only: each 1 m check target found in the orthophoto within 5 m of its surveyed\n"
      "             centre by correlation with the ideal target, refined below a cell; weak or ambiguous\n"
      "             matches are reported as not found; horizontal RMSE over the found ones\n"
      "Frames: the world frame is local ENU at the simulated GNSS's origin (its latitude_deg, longitude_deg,\n"
      "height_m; default 47.3977, 8.5456, 488 as in the shipped sim configs), the map frame local ENU at\n"
      "map.txt's anchor (navigation.origin). When they are the same point, or the map has no anchor, the\n"
      "frames are taken as one (a navigation without origin starts at its first fix: the figures then hold\n"
      "that offset); otherwise the truth is converted into the map frame. A map made with\n"
      "mapping: {pose: truth} is in the world frame whatever its anchor: give --world-origin as its anchor.\n"
      "  --json FILE  also writes the figures and the per-point table as one JSON object to FILE\n",
      out);
  return out == stdout ? 0 : 2;
}

struct Args {
  std::string map_dir, world, json_path;
  std::uint64_t seed = 1;
  mapper::GeodeticAnchor world_origin = apps::kSimWorldOrigin;
};

std::string parse_args(int argc, char** argv, Args& a) {
  for (int i = 0; i < argc; ++i) {
    const std::string opt = argv[i];
    if (opt.rfind("--", 0) != 0) {
      if (!a.map_dir.empty()) return "one MAPDIR only, got '" + a.map_dir + "' and '" + opt + "'";
      a.map_dir = opt;
      continue;
    }
    if (i + 1 >= argc) return opt + " needs a value";
    const char* value = argv[++i];
    if (opt == "--world") {
      a.world = value;
      if (a.world != "field" && a.world != "mine" && a.world != "room") {
        return "--world must be field, mine or room, got '" + a.world + "'";
      }
    } else if (opt == "--seed") {
      char* end = nullptr;
      errno = 0;
      const unsigned long long seed = std::strtoull(value, &end, 10);
      if (end == value || *end != '\0' || errno != 0 || value[0] == '-') return "--seed must be a non-negative integer, got '" + std::string(value) + "'";
      a.seed = seed;
    } else if (opt == "--world-origin") {
      mapper::GeodeticAnchor o;
      int consumed = 0;
      if (std::sscanf(value, "%lf,%lf,%lf%n", &o.latitude_deg, &o.longitude_deg, &o.height_m, &consumed) != 3 ||
          value[consumed] != '\0') {
        return "--world-origin must be LAT,LON,H (degrees, degrees, metres), got '" + std::string(value) + "'";
      }
      a.world_origin = o;
    } else if (opt == "--json") {
      a.json_path = value;
    } else {
      return "unknown option '" + opt + "'";
    }
  }
  if (a.map_dir.empty()) return "MAPDIR is required";
  if (a.world.empty()) return "--world is required";
  return {};
}

std::string stats_json(const apps::ErrorStats& s) {
  char text[200];
  std::snprintf(text, sizeof text, "{\"count\": %zu, \"mean_m\": %.6f, \"rmse_m\": %.6f, \"p95_abs_m\": %.6f, \"max_abs_m\": %.6f}",
                s.count, s.mean_m, s.rmse_m, s.p95_abs_m, s.max_abs_m);
  return text;
}

std::string to_json(const Args& a, const apps::MapEvaluation& e) {
  char buf[512];
  std::string j = "{\"map\": " + apps::json_quote(a.map_dir) + ", \"world\": " + apps::json_quote(a.world);
  std::snprintf(buf, sizeof buf, ", \"seed\": %" PRIu64 ", \"resolution_m\": %.6f, \"frames_identity\": %s", a.seed, e.resolution_m,
                e.frames_identity ? "true" : "false");
  j += buf;
  std::snprintf(buf, sizeof buf, ", \"dsm\": {\"tiles\": %zu, \"tiles_damaged\": %zu, \"cells_with_height\": %zu, \"cells_without_truth\": %zu, \"error\": ",
                e.dsm.tiles, e.dsm.tiles_damaged, e.dsm.cells_with_height, e.dsm.cells_without_truth);
  j += buf + stats_json(e.dsm.error) + ", \"error_5m_grid\": " + stats_json(e.dsm.error_5m_grid) + ", \"check_points\": " +
       stats_json(e.check_dz) + "}";
  std::snprintf(buf, sizeof buf,
                ", \"ortho\": {\"check_points\": %zu, \"in_coverage\": %zu, \"found\": %zu, \"rmse_m\": %.6f, \"rmse_x_m\": %.6f, "
                "\"rmse_y_m\": %.6f, \"mean_dx_m\": %.6f, \"mean_dy_m\": %.6f}",
                e.points.size(), e.ortho_in_coverage, e.ortho_found, e.ortho_rmse_m, e.ortho_rmse_x_m, e.ortho_rmse_y_m,
                e.ortho_mean_dx_m, e.ortho_mean_dy_m);
  j += buf;
  j += ", \"points\": [";
  for (std::size_t k = 0; k < e.points.size(); ++k) {
    const apps::CheckPointResult& p = e.points[k];
    std::snprintf(buf, sizeof buf, "%s{\"id\": %d, \"truth\": [%.4f, %.4f, %.4f], \"dsm_dz_m\": ", k == 0 ? "" : ", ", p.id,
                  p.truth_m.x(), p.truth_m.y(), p.truth_m.z());
    j += buf;
    if (p.dsm_dz_m) {
      std::snprintf(buf, sizeof buf, "%.4f", *p.dsm_dz_m);
      j += buf;
    } else {
      j += "null";
    }
    std::snprintf(buf, sizeof buf, ", \"in_coverage\": %s, \"found\": %s", p.in_coverage ? "true" : "false", p.found ? "true" : "false");
    j += buf;
    if (p.in_coverage) {
      std::snprintf(buf, sizeof buf, ", \"found_xy\": [%.4f, %.4f], \"dx_m\": %.4f, \"dy_m\": %.4f, \"score\": %.4f, \"contrast\": %.4f, \"second_peak\": %.4f",
                    p.found_x_m, p.found_y_m, p.dx_m, p.dy_m, p.score, p.contrast, p.second_peak);
      j += buf;
    }
    if (!p.found) j += ", \"reason\": " + apps::json_quote(p.reason);
    j += "}";
  }
  j += "], \"warnings\": [";
  for (std::size_t k = 0; k < e.warnings.size(); ++k) j += (k == 0 ? "" : ", ") + apps::json_quote(e.warnings[k]);
  return j + "]}\n";
}

void print_stats(const char* label, const apps::ErrorStats& s) {
  std::printf("%-22s n %-9zu bias %+8.3f m  RMSE %7.3f m  p95|e| %7.3f m  max|e| %7.3f m\n", label, s.count, s.mean_m, s.rmse_m,
              s.p95_abs_m, s.max_abs_m);
}

void print_text(const Args& a, const apps::MapEvaluation& e) {
  std::printf("map %s against world %s (seed %" PRIu64 "), %.3f m cells, map frame %s\n", a.map_dir.c_str(), a.world.c_str(), a.seed,
              e.resolution_m, e.frames_identity ? "= world frame" : "converted from the world frame through WGS84");
  for (const std::string& w : e.warnings) std::printf("warning: %s\n", w.c_str());
  std::printf("DSM: %zu tiles (%zu damaged), %zu cells with a height, %zu without a world surface under them\n", e.dsm.tiles,
              e.dsm.tiles_damaged, e.dsm.cells_with_height, e.dsm.cells_without_truth);
  print_stats("DSM cells", e.dsm.error);
  print_stats("DSM on a 5 m grid", e.dsm.error_5m_grid);
  if (e.points.empty()) return;
  print_stats("DSM at check points", e.check_dz);
  std::printf("\n  id   truth x    truth y    DSM dz    found x    found y      dx      dy   score  result\n");
  for (const apps::CheckPointResult& p : e.points) {
    char dz[16] = "     -";
    if (p.dsm_dz_m) std::snprintf(dz, sizeof dz, "%+7.3f", *p.dsm_dz_m);
    if (!p.in_coverage) {
      std::printf("%4d %9.3f  %9.3f  %8s  %s\n", p.id, p.truth_m.x(), p.truth_m.y(), dz, p.reason.c_str());
      continue;
    }
    std::printf("%4d %9.3f  %9.3f  %8s  %9.3f  %9.3f  %+6.3f  %+6.3f  %5.2f  %s\n", p.id, p.truth_m.x(), p.truth_m.y(), dz,
                p.found_x_m, p.found_y_m, p.dx_m, p.dy_m, p.score, p.found ? "found" : p.reason.c_str());
  }
  std::printf("\northo: %zu check points, %zu in coverage, %zu found; horizontal RMSE %.3f m (x %.3f, y %.3f), mean dx %+.3f dy %+.3f m\n",
              e.points.size(), e.ortho_in_coverage, e.ortho_found, e.ortho_rmse_m, e.ortho_rmse_x_m, e.ortho_rmse_y_m,
              e.ortho_mean_dx_m, e.ortho_mean_dy_m);
}

}  // namespace

int cmd_eval_map(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) return usage(stdout);
  }
  Args args;
  const std::string problem = parse_args(argc, argv, args);
  if (!problem.empty()) {
    std::fprintf(stderr, "strata eval map: %s\n\n", problem.c_str());
    return usage(stderr);
  }
  auto store = mapper::TileStore::open_existing(args.map_dir);
  if (!store.ok()) {
    std::fprintf(stderr, "strata eval map: %s\n", store.error().message.c_str());
    return 1;
  }
  auto frames = apps::MapWorldFrames::create(store.value()->georeference() ? std::optional(store.value()->georeference()->anchor) : std::nullopt,
                                             args.world_origin);
  if (!frames.ok()) {
    std::fprintf(stderr, "strata eval map: --world-origin: %s\n", frames.error().message.c_str());
    return 2;
  }
  auto scenario = apps::SimScenario::create(apps::ScenarioConfig{args.world, ""}, args.seed);
  if (!scenario.ok()) {
    std::fprintf(stderr, "strata eval map: %s\n", scenario.error().message.c_str());
    return 1;
  }
  const auto* field = dynamic_cast<const sim::world::FieldWorld*>(&scenario.value()->world());
  apps::MapEvaluationOptions options;
  options.open_sky = field != nullptr;
  const auto evaluation = apps::evaluate_map(*store.value(), scenario.value()->world(),
                                             field ? field->check_points() : std::span<const sim::world::CheckPoint>(),
                                             frames.value(), options);
  if (!evaluation.ok()) {
    std::fprintf(stderr, "strata eval map: %s\n", evaluation.error().message.c_str());
    return 1;
  }
  print_text(args, evaluation.value());
  if (!args.json_path.empty()) {
    const std::string text = to_json(args, evaluation.value());
    FILE* f = std::fopen(args.json_path.c_str(), "w");
    const bool written = f != nullptr && std::fwrite(text.data(), 1, text.size(), f) == text.size();
    const int saved_errno = errno;
    if (f != nullptr && std::fclose(f) != 0 && written) {
      std::fprintf(stderr, "strata eval map: %s: close failed: %s\n", args.json_path.c_str(), std::strerror(errno));
      return 1;
    }
    if (!written) {
      std::fprintf(stderr, "strata eval map: %s: cannot write: %s\n", args.json_path.c_str(), std::strerror(saved_errno));
      return 1;
    }
  }
  return 0;
}

}  // namespace strata::cli
