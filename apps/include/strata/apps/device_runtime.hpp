#pragma once
// What the daemon knows of one configured device: the tasks it needs, its health counters, and how to
// stop it. Each device kind (rplidar, bmi055, ...) provides a factory in device_registry.cpp.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strata/apps/config.hpp"
#include "strata/core/clock.hpp"
#include "strata/core/status.hpp"
#include "strata/rtos_sim/executive.hpp"

namespace strata::apps {

// Read by the health task while the device runs, possibly from another thread: implementations keep
// the counters in atomics or otherwise make the snapshot safe.
struct DeviceHealth {
  std::uint64_t samples = 0;  // typed samples published
  std::uint64_t drops = 0;    // samples lost (queue full, buffer overflow, gaps)
  std::uint64_t errors = 0;   // protocol or bus errors
  bool connected = false;
  std::uint64_t record_drops = 0;  // messages the recorder's slot queues refused (recording on)
};

class DeviceRuntime {
 public:
  virtual ~DeviceRuntime() = default;
  virtual std::string_view name() const = 0;
  virtual std::string_view kind() const = 0;
  // Start-up: adds the device's tasks (its driver, and in simulation its emulator's timing).
  virtual core::InitStatus register_tasks(rtos_sim::Executive& executive) = 0;
  virtual DeviceHealth health() const = 0;
  // After the tasks have stopped: puts the device in a safe state (motor off, streams stopped).
  virtual void shutdown() = 0;
};

class Recorder;
class ReplaySession;
class SimScenario;
class NavigationTask;
class MappingTask;

struct DeviceContext {
  Backend backend = Backend::sim;
  const core::Clock* clock = nullptr;
  std::uint64_t seed = 1;
  std::filesystem::path source;  // the config file, for error messages
  Recorder* recorder = nullptr;  // set when `record:` is on: devices add their streams and channels
  ReplaySession* replay = nullptr;  // backend: replay - the log the devices' interfaces answer from
  const SimScenario* scenario = nullptr;  // sim backend with `sim:` - the world and flight to follow
  NavigationTask* navigation = nullptr;   // with `navigation:` - where the named IMU and GNSS hand over
  NavigationConfig navigation_config{};
  MappingTask* mapping = nullptr;         // with `mapping:` - where the named lidar, depth camera and gimbal hand over
  MappingConfig mapping_config{};
};

using DeviceFactory = core::InitResult<std::unique_ptr<DeviceRuntime>> (*)(const DeviceConfig&, const DeviceContext&);

struct DeviceKind {
  std::string_view kind;
  std::string_view summary;
  DeviceFactory make;
};

// The common case of register_tasks(): one periodic task with its modelled cost (rtos_sim).
core::InitStatus add_periodic_task(rtos_sim::Executive& executive, core::Task& task, core::Duration period,
                                   int priority, core::Duration modelled_cost);

// Drains a driver's queue and counts what it took: the consumer a device runs until the estimator or
// mapper takes that role, so that queues never fill and drops mean what they say. With a recording
// on, each item is also handed to on_item (which encodes it into the device's record stream).
template <typename Queue, typename Item>
class QueueDrainTask final : public core::Task {
 public:
  using OnItem = void (*)(void* context, const Item& item);
  QueueDrainTask(std::string name, Queue& queue) : name_(std::move(name)), queue_(queue) {}
  std::string_view name() const override { return name_; }
  // Start-up only.
  void set_on_item(OnItem on_item, void* context) {
    on_item_ = on_item;
    context_ = context;
  }
  void step(core::Timestamp) override {
    while (queue_.try_pop(latest_)) {
      if (on_item_) on_item_(context_, latest_);
      taken_.store(taken_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
  }
  std::uint64_t taken() const { return taken_.load(std::memory_order_relaxed); }

 private:
  std::string name_;
  Queue& queue_;
  Item latest_{};
  OnItem on_item_ = nullptr;
  void* context_ = nullptr;
  std::atomic<std::uint64_t> taken_{0};
};

// Every kind this build can run.
const std::vector<DeviceKind>& device_kinds();
core::InitResult<std::unique_ptr<DeviceRuntime>> make_device(const DeviceConfig& config, const DeviceContext& context);

}  // namespace strata::apps
