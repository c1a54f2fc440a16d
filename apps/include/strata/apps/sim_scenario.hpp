#pragma once
// The simulated world and flight the sim backend's emulators follow (config `sim:`): a seeded world
// (mine, field, room) and a trajectory with exact derivatives through it. Built once at start-up and
// shared, read-only, by every emulator and the truth recorder.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strata/apps/config.hpp"
#include "strata/core/status.hpp"
#include "strata/sim/flights/lawnmower_survey.hpp"
#include "strata/sim/sensor_mount.hpp"
#include "strata/sim/trajectory.hpp"
#include "strata/sim/world/world.hpp"

namespace strata::apps {

// The flights each world offers, its default first.
std::vector<std::string> flights_of(std::string_view world);

class SimScenario {
 public:
  static core::InitResult<std::unique_ptr<SimScenario>> create(const ScenarioConfig& config, std::uint64_t seed);

  const sim::world::World& world() const { return *world_; }
  const sim::Trajectory& trajectory() const { return *trajectory_; }
  // What a scene-mode emulator samples (both outlive it: the scenario lives as long as the daemon).
  sim::SceneRef scene() const { return {world_.get(), trajectory_.get()}; }
  double duration_s() const { return trajectory_->duration_s(); }
  // A survey flight's planned photos (trigger time on the trajectory, body position in the world
  // frame), in flight order; empty for other flights.
  const std::vector<sim::SurveyPhoto>& survey_photos() const { return survey_photos_; }
  const std::string& world_name() const { return world_name_; }
  const std::string& flight_name() const { return flight_name_; }

 private:
  SimScenario() = default;
  std::unique_ptr<sim::world::World> world_;
  std::unique_ptr<sim::Trajectory> trajectory_;
  std::vector<sim::SurveyPhoto> survey_photos_;
  std::string world_name_, flight_name_;
};

}  // namespace strata::apps
