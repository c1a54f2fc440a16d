// strata eval ate|rpe: trajectory accuracy of a TUM-format estimate against a reference
// (docs/evaluation.md); strata eval relations: an estimate against the reference relations of the
// Freiburg SLAM benchmark (docs/freiburg-metric.md); strata eval map: a map's accuracy against its
// simulated world (cmd_eval_map.cpp).
// Exit code 0 on success, 1 when a file or the evaluation fails, 2 on usage errors.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "commands.hpp"
#include "strata/apps/run_summary_json.hpp"
#include "strata/estimator/eval/ate.hpp"
#include "strata/estimator/eval/relations.hpp"
#include "strata/estimator/eval/rpe.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"

namespace strata::cli {

namespace {

namespace ev = estimator::eval;

int usage(FILE* out) {
  std::fputs(
      "usage: strata eval ate|rpe --est FILE --ref FILE [--align se3|sim3|none] [--max-dt S] [--offset S]\n"
      "                           [--delta N --delta-unit s|m] [--json]\n"
      "       strata eval relations --est FILE --relations FILE [--json]\n"
      "       strata eval map MAPDIR --world field|mine|room [--seed N] [--json FILE]   (see strata eval map --help)\n"
      "Compares an estimated trajectory with a reference, both in TUM format (timestamp tx ty tz qx qy qz qw).\n"
      "  ate           absolute trajectory error after alignment (default se3; --max-dt default 0.02 s)\n"
      "  rpe           relative pose error over pairs --delta apart (default 1 s; --max-dt default twice the\n"
      "                reference's median interval; --align sim3 scales the estimate by the ATE sim3 fit)\n"
      "  relations     the relations metric of the Freiburg SLAM benchmark (Kuemmerle et al. 2009): mean and\n"
      "                sample std of e_t, e_t^2, e_r, e_r^2 over a .relations file (t1 t2 x y z roll pitch yaw);\n"
      "                the estimate is interpolated at the relation stamps, relations outside it are skipped\n"
      "  --offset S    added to the estimate's timestamps before matching\n"
      "  --json        one JSON object instead of text\n"
      "See docs/evaluation.md.\n",
      out);
  return out == stdout ? 0 : 2;
}

// Times and spans are bounded so that they convert to nanoseconds without overflow.
constexpr double kMaxSeconds = 1e8;

bool parse_number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(out);
}

void print_stats_text(const char* name, const ev::ErrorStats& s, double unit_scale, const char* unit) {
  const struct {
    const char* label;
    double value;
  } rows[] = {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std}, {"min", s.min}, {"max", s.max}};
  for (const auto& r : rows) std::printf("%s.%-6s %.6f %s\n", name, r.label, r.value * unit_scale, unit);
}

std::string stats_json(const ev::ErrorStats& s, double unit_scale) {
  char text[320];
  std::snprintf(text, sizeof text,
                "{\"rmse\": %.9g, \"mean\": %.9g, \"median\": %.9g, \"std\": %.9g, \"min\": %.9g, \"max\": %.9g}",
                s.rmse * unit_scale, s.mean * unit_scale, s.median * unit_scale, s.std * unit_scale,
                s.min * unit_scale, s.max * unit_scale);
  return text;
}

struct Args {
  std::string metric, est_path, ref_path, relations_path;
  bool trajectory_options_given = false;  // an option of ate/rpe only
  ev::Alignment alignment = ev::Alignment::se3;
  std::optional<double> max_dt_s;
  double offset_s = 0.0;
  std::optional<double> delta;
  ev::DeltaUnit delta_unit = ev::DeltaUnit::seconds;
  bool delta_unit_given = false;
  bool json = false;
};

// Returns an empty string when the arguments are valid, else what was wrong.
std::string parse_args(int argc, char** argv, Args& a) {
  a.metric = argv[0];
  if (a.metric != "ate" && a.metric != "rpe" && a.metric != "relations") {
    return "the metric must be ate, rpe or relations, got '" + a.metric + "'";
  }
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i];
    if (opt == "--json") {
      a.json = true;
      continue;
    }
    if (i + 1 >= argc) return opt + " needs a value";
    const char* value = argv[++i];
    double number = 0.0;
    a.trajectory_options_given = a.trajectory_options_given || (opt != "--est" && opt != "--relations");
    if (opt == "--est") {
      a.est_path = value;
    } else if (opt == "--relations") {
      a.relations_path = value;
    } else if (opt == "--ref") {
      a.ref_path = value;
    } else if (opt == "--align") {
      const std::string v = value;
      if (v == "se3") a.alignment = ev::Alignment::se3;
      else if (v == "sim3") a.alignment = ev::Alignment::sim3;
      else if (v == "none") a.alignment = ev::Alignment::none;
      else return "--align must be se3, sim3 or none, got '" + v + "'";
    } else if (opt == "--max-dt") {
      if (!parse_number(value, number) || number <= 0.0 || number > kMaxSeconds) {
        return "--max-dt must be a positive number of seconds (at most 1e8)";
      }
      a.max_dt_s = number;
    } else if (opt == "--offset") {
      if (!parse_number(value, number) || std::fabs(number) > kMaxSeconds) {
        return "--offset must be a number of seconds (at most 1e8 either way)";
      }
      a.offset_s = number;
    } else if (opt == "--delta") {
      if (!parse_number(value, number) || number <= 0.0) return "--delta must be a positive number";
      a.delta = number;
    } else if (opt == "--delta-unit") {
      const std::string v = value;
      if (v == "s") a.delta_unit = ev::DeltaUnit::seconds;
      else if (v == "m") a.delta_unit = ev::DeltaUnit::metres;
      else return "--delta-unit must be s or m, got '" + v + "'";
      a.delta_unit_given = true;
    } else {
      return "unknown option '" + opt + "'";
    }
  }
  if (a.metric == "relations") {
    if (a.est_path.empty() || a.relations_path.empty()) return "--est and --relations are required";
    if (a.trajectory_options_given) return "relations takes only --est, --relations and --json";
    return {};
  }
  if (!a.relations_path.empty()) return "--relations applies to the relations metric only";
  if (a.est_path.empty() || a.ref_path.empty()) return "--est and --ref are required";
  if (a.metric == "ate" && (a.delta || a.delta_unit_given)) return "--delta and --delta-unit apply to rpe only";
  return {};
}

int run_ate(const Args& a, const ev::Trajectory& ref, const ev::Trajectory& est) {
  ev::AteOptions options;
  options.alignment = a.alignment;
  if (a.max_dt_s) options.max_difference = core::Duration::from_seconds(*a.max_dt_s);
  options.offset = core::Duration::from_seconds(a.offset_s);
  const auto result = ev::compute_ate(ref, est, options);
  if (!result.ok()) {
    std::fprintf(stderr, "strata eval: %s\n", result.error().message.c_str());
    return 1;
  }
  const ev::AteResult& r = result.value();
  const double rotation_deg = Eigen::AngleAxisd(r.T_ref_est.R_dst_src).angle() * 180.0 / M_PI;
  const estimator::Vec3& t = r.T_ref_est.t_dst_src;
  if (a.json) {
    std::printf(
        "{\"metric\": \"ate\", \"est\": %s, \"est_poses\": %zu, \"ref\": %s, \"ref_poses\": %zu, \"alignment\": \"%s\", "
        "\"max_dt_s\": %.9g, \"offset_s\": %.9g, \"matched\": %zu, \"scale\": %.9g, \"rotation_deg\": %.9g, "
        "\"translation\": [%.9g, %.9g, %.9g], \"translation_error_m\": %s}\n",
        apps::json_quote(a.est_path).c_str(), est.size(), apps::json_quote(a.ref_path).c_str(), ref.size(),
        ev::to_string(a.alignment), options.max_difference.to_seconds(), a.offset_s, r.matched, r.T_ref_est.scale,
        rotation_deg, t.x(), t.y(), t.z(), stats_json(r.translation_m, 1.0).c_str());
    return 0;
  }
  std::printf("ate: est %s (%zu poses), ref %s (%zu poses)\n", a.est_path.c_str(), est.size(), a.ref_path.c_str(),
              ref.size());
  std::printf("matched %zu pose pairs (max-dt %g s, offset %g s)\n", r.matched, options.max_difference.to_seconds(),
              a.offset_s);
  std::printf("alignment %s: scale %.9g, rotation %.6f deg, translation %.6f %.6f %.6f m\n",
              ev::to_string(a.alignment), r.T_ref_est.scale, rotation_deg, t.x(), t.y(), t.z());
  print_stats_text("translation_error", r.translation_m, 1.0, "m");
  return 0;
}

int run_rpe(const Args& a, const ev::Trajectory& ref, const ev::Trajectory& est) {
  ev::RpeOptions options;
  options.delta = a.delta.value_or(1.0);
  options.unit = a.delta_unit;
  options.offset = core::Duration::from_seconds(a.offset_s);
  if (a.max_dt_s) options.max_difference = core::Duration::from_seconds(*a.max_dt_s);
  if (a.alignment == ev::Alignment::sim3) {
    // Relative motions do not change under a rigid transform; only the scale matters.
    ev::AteOptions ate;
    ate.alignment = ev::Alignment::sim3;
    ate.offset = options.offset;
    if (a.max_dt_s) ate.max_difference = *options.max_difference;
    const auto fit = ev::compute_ate(ref, est, ate);
    if (!fit.ok()) {
      std::fprintf(stderr, "strata eval: scale for --align sim3: %s\n", fit.error().message.c_str());
      return 1;
    }
    options.scale = fit.value().T_ref_est.scale;
  }
  const auto result = ev::compute_rpe(ref, est, options);
  if (!result.ok()) {
    std::fprintf(stderr, "strata eval: %s\n", result.error().message.c_str());
    return 1;
  }
  const ev::RpeResult& r = result.value();
  const char* unit = a.delta_unit == ev::DeltaUnit::seconds ? "s" : "m";
  const double to_deg = 180.0 / M_PI;
  if (a.json) {
    std::printf(
        "{\"metric\": \"rpe\", \"est\": %s, \"est_poses\": %zu, \"ref\": %s, \"ref_poses\": %zu, \"delta\": %.9g, "
        "\"delta_unit\": \"%s\", \"max_dt_s\": %.9g, \"offset_s\": %.9g, \"scale\": %.9g, \"pairs\": %zu, "
        "\"translation_error_m\": %s, \"rotation_error_deg\": %s}\n",
        apps::json_quote(a.est_path).c_str(), est.size(), apps::json_quote(a.ref_path).c_str(), ref.size(), options.delta,
        unit, r.max_difference_used.to_seconds(), a.offset_s, options.scale, r.pairs,
        stats_json(r.translation_m, 1.0).c_str(), stats_json(r.rotation_rad, to_deg).c_str());
    return 0;
  }
  std::printf("rpe: est %s (%zu poses), ref %s (%zu poses)\n", a.est_path.c_str(), est.size(), a.ref_path.c_str(),
              ref.size());
  std::printf("compared %zu pose pairs (delta %g %s, max-dt %g s, offset %g s, scale %.9g)\n", r.pairs, options.delta,
              unit, r.max_difference_used.to_seconds(), a.offset_s, options.scale);
  print_stats_text("translation_error", r.translation_m, 1.0, "m");
  print_stats_text("rotation_error", r.rotation_rad, to_deg, "deg");
  return 0;
}

std::string mean_std_json(const ev::MeanStd& s) {
  char text[96];
  std::snprintf(text, sizeof text, "{\"mean\": %.9g, \"std\": %.9g}", s.mean, s.std);
  return text;
}

int run_relations(const Args& a, const ev::Trajectory& est) {
  const auto relations = ev::read_relations(a.relations_path);
  if (!relations.ok()) {
    std::fprintf(stderr, "strata eval: %s\n", relations.error().message.c_str());
    return 1;
  }
  const auto result = ev::compute_relations_metric(est, relations.value());
  if (!result.ok()) {
    std::fprintf(stderr, "strata eval: %s\n", result.error().message.c_str());
    return 1;
  }
  const ev::RelationsMetric& r = result.value();
  if (a.json) {
    std::printf(
        "{\"metric\": \"relations\", \"est\": %s, \"est_poses\": %zu, \"relations\": %s, \"relation_count\": %zu, "
        "\"used\": %zu, \"skipped\": %zu, \"translation_error_m\": %s, \"translation_error_squared_m2\": %s, "
        "\"rotation_error_deg\": %s, \"rotation_error_squared_deg2\": %s}\n",
        apps::json_quote(a.est_path).c_str(), est.size(), apps::json_quote(a.relations_path).c_str(),
        relations.value().size(), r.used, r.skipped, mean_std_json(r.translation_m).c_str(),
        mean_std_json(r.translation_squared_m2).c_str(), mean_std_json(r.rotation_deg).c_str(),
        mean_std_json(r.rotation_squared_deg2).c_str());
    return 0;
  }
  std::printf("relations: est %s (%zu poses), relations %s (%zu)\n", a.est_path.c_str(), est.size(),
              a.relations_path.c_str(), relations.value().size());
  std::printf("used %zu relations, skipped %zu (a stamp outside the estimate)\n", r.used, r.skipped);
  const struct {
    const char* label;
    const ev::MeanStd& value;
    const char* unit;
  } rows[] = {{"abs_translational_error", r.translation_m, "m"},
              {"sqr_translational_error", r.translation_squared_m2, "m^2"},
              {"abs_rotational_error", r.rotation_deg, "deg"},
              {"sqr_rotational_error", r.rotation_squared_deg2, "deg^2"}};
  for (const auto& row : rows) {
    std::printf("%-23s %.6f \u00b1 %.6f %s\n", row.label, row.value.mean, row.value.std, row.unit);
  }
  return 0;
}

}  // namespace

int cmd_eval(int argc, char** argv) {
  if (argc < 1 || std::strcmp(argv[0], "--help") == 0) return usage(argc < 1 ? stderr : stdout);
  if (std::strcmp(argv[0], "map") == 0) return cmd_eval_map(argc - 1, argv + 1);
  Args args;
  const std::string problem = parse_args(argc, argv, args);
  if (!problem.empty()) {
    std::fprintf(stderr, "strata eval: %s\n\n", problem.c_str());
    return usage(stderr);
  }
  const auto est = ev::read_tum(args.est_path);
  if (!est.ok()) {
    std::fprintf(stderr, "strata eval: %s\n", est.error().message.c_str());
    return 1;
  }
  if (args.metric == "relations") return run_relations(args, est.value());
  const auto ref = ev::read_tum(args.ref_path);
  if (!ref.ok()) {
    std::fprintf(stderr, "strata eval: %s\n", ref.error().message.c_str());
    return 1;
  }
  return args.metric == "ate" ? run_ate(args, ref.value(), est.value()) : run_rpe(args, ref.value(), est.value());
}

}  // namespace strata::cli
