#include "strata/apps/sim_scenario.hpp"

#include <algorithm>
#include <charconv>

#include "strata/sim/flights/hover_and_turn.hpp"
#include "strata/sim/flights/lawnmower_survey.hpp"
#include "strata/sim/flights/roadway_flight.hpp"
#include "strata/sim/world/field_world.hpp"
#include "strata/sim/world/mine_world.hpp"
#include "strata/sim/world/room_world.hpp"

namespace strata::apps {

namespace {

// The survey altitudes the OpenREALM flights were flown at (docs/simulation.md).
constexpr int kSurveyHeights_m[] = {80, 100, 120, 150};

core::InitError unknown_flight(const std::string& world, const std::string& flight) {
  std::string known;
  for (const std::string& f : flights_of(world)) known += (known.empty() ? "" : ", ") + f;
  return core::InitError{core::ErrorCode::config_error,
                         "sim: flight '" + flight + "' is not one of world " + world + "'s (" + known + ")"};
}

template <typename T>
std::unique_ptr<sim::Trajectory> owned(T trajectory) {
  return std::make_unique<T>(std::move(trajectory));
}

// A trajectory moved by a constant offset and started after a rest: the survey planner centres its
// lines on the origin, the field spans [0, size] from it; and a survey vehicle stands on the ground
// before take-off, where the navigation measures its gyroscope's offset. Derivatives and attitude are
// unchanged (the flight starts from rest, so the rest is its first point held).
class ShiftedTrajectory final : public sim::Trajectory {
 public:
  ShiftedTrajectory(std::unique_ptr<sim::Trajectory> inner, const Eigen::Vector3d& offset_m, double rest_s)
      : inner_(std::move(inner)), offset_m_(offset_m), rest_s_(rest_s) {}
  sim::TrajectoryPoint at(double t_s) const override {
    sim::TrajectoryPoint p = inner_->at(std::max(0.0, t_s - rest_s_));
    p.t_s = t_s;
    p.p_world_body_m += offset_m_;
    return p;
  }
  double duration_s() const override { return rest_s_ + inner_->duration_s(); }

 private:
  std::unique_ptr<sim::Trajectory> inner_;
  Eigen::Vector3d offset_m_;
  double rest_s_;
};

// On the ground before a survey's take-off: the navigation needs 3 s at rest to measure the
// gyroscope's offset (estimator/ins/gyro_rest_calibration.hpp); ten is a pilot's pre-flight check.
constexpr double kSurveyRest_s = 10.0;
// Hovering still at A before the roadway flight: the lidar's first revolutions (after its 0.7 s
// spin-up) and the filter's first seconds see the vehicle at its start, which fixes the scan map's
// frame and shows the gyroscope's offset.
constexpr double kRoadwayRest_s = 5.0;

}  // namespace

std::vector<std::string> flights_of(std::string_view world) {
  if (world == "mine") return {"roadway", "hover"};
  if (world == "field") {
    std::vector<std::string> f;
    for (int h : kSurveyHeights_m) f.push_back("survey-" + std::to_string(h));
    f.emplace_back("hover");
    // The default is the 100 m survey, as OpenREALM's main flight.
    std::swap(f[0], f[1]);
    return f;
  }
  if (world == "room") return {"hover"};
  return {};
}

core::InitResult<std::unique_ptr<SimScenario>> SimScenario::create(const ScenarioConfig& config, std::uint64_t seed) {
  const std::vector<std::string> flights = flights_of(config.world);
  if (flights.empty()) {
    return core::InitError{core::ErrorCode::config_error,
                           "sim: world '" + config.world + "' is not one of mine, field, room"};
  }
  std::unique_ptr<SimScenario> s(new SimScenario());
  s->world_name_ = config.world;
  s->flight_name_ = config.flight.empty() ? flights.front() : config.flight;
  bool known = false;
  for (const std::string& f : flights) known = known || f == s->flight_name_;
  if (!known) return unknown_flight(config.world, s->flight_name_);

  sim::HoverTurn hover;
  if (config.world == "mine") {
    STRATA_TRY(mine, sim::world::MineWorld::create(sim::world::MineGeometry{}, seed));
    const std::vector<Eigen::Vector3d> centreline = mine->centreline_waypoints();
    if (s->flight_name_ == "roadway") {
      STRATA_TRY(flight, sim::roadway_flight(centreline));
      s->trajectory_ = std::make_unique<ShiftedTrajectory>(owned(std::move(flight)), Eigen::Vector3d::Zero(), kRoadwayRest_s);
    }
    hover.centre_world_m = centreline.front() + Eigen::Vector3d(5.0, 0.0, 2.0);  // in the straight, mid-height
    s->world_ = std::move(mine);
  } else if (config.world == "field") {
    const sim::world::FieldLayout layout;
    STRATA_TRY(field, sim::world::FieldWorld::create(layout, seed));
    // Heights are above the ground at the field's centre (the planner assumes flat ground).
    const Eigen::Vector2d centre(layout.size_x_m / 2.0, layout.size_y_m / 2.0);
    const double ground_m = field->ground_height_m(centre.x(), centre.y()).value_or(0.0);
    if (s->flight_name_.rfind("survey-", 0) == 0) {
      sim::SurveyPlan plan;
      plan.field_size_m = Eigen::Vector2d(layout.size_x_m, layout.size_y_m);
      int height = 0;
      const std::string h = s->flight_name_.substr(7);
      std::from_chars(h.data(), h.data() + h.size(), height);
      plan.height_m = height;
      STRATA_TRY(survey, sim::lawnmower_survey(plan));
      const Eigen::Vector3d offset_m(centre.x(), centre.y(), ground_m);
      for (const sim::SurveyPhoto& photo : survey.photos) s->survey_photos_.push_back({photo.t_s + kSurveyRest_s, photo.p_world_m + offset_m});
      s->trajectory_ = std::make_unique<ShiftedTrajectory>(owned(std::move(survey.trajectory)), offset_m, kSurveyRest_s);
    }
    hover.centre_world_m = Eigen::Vector3d(centre.x(), centre.y(), ground_m + 30.0);
    s->world_ = std::move(field);
  } else {
    s->world_ = std::make_unique<sim::world::RoomWorld>(seed);
    hover.centre_world_m = Eigen::Vector3d(3.0, 2.0, 1.3);
    hover.sway_amplitude_m = Eigen::Vector3d(0.3, 0.3, 0.1);  // the room is 6 x 4 m
  }
  if (!s->trajectory_) {  // hover
    STRATA_TRY(flight, sim::hover_and_turn(hover));
    s->trajectory_ = owned(std::move(flight));
  }
  return s;
}

}  // namespace strata::apps
