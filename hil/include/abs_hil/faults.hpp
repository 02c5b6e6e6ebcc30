// Fault injection of the scenario's [[fault]] entries (docs/scenarios.md,
// docs/safety.md). One object per run; the same object serves the in-process
// loop and the HIL processes:
//
//   per period, plant side:   begin_period(t)
//                             sensors(readings)          before PlantNodes::sensor_frames
//                             frames = to_bcu(frames)    between PlantNodes and the BCU
//                             plant(plant)               actuator and runway faults
//   BCU side:                 if (restart_bcu()) abs_bcu_init(...)
//                             frames = to_plant(frames)  between the BCU and PlantNodes
//
// Everything is deterministic (seeded); frames held back by frame_delay and
// frame_reorder come out of a later to_bcu()/to_plant() call.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "abs_hil/bcu_restarts.hpp"
#include "abs_hil/scenario.hpp"
#include "abs_plant/plant.hpp"

extern "C" {
#include "abs/messages.h"
}

namespace abs_hil {

class FaultInjector {
 public:
  FaultInjector(const std::vector<FaultConfig>& faults, double dt_s, std::uint64_t seed = 1);

  // Marks which faults are active at time t (s since brake application).
  void begin_period(double t_s);

  // Sensor faults on what the plant's sensors read.
  void sensors(abs_plant::SensorReadings& r);

  // Bus faults on one period's frames in each direction.
  std::vector<abs_can_frame_t> to_bcu(const std::vector<abs_can_frame_t>& frames);
  std::vector<abs_can_frame_t> to_plant(const std::vector<abs_can_frame_t>& frames);

  // Actuator and runway faults, set and cleared on the plant as faults start and end.
  void plant(abs_plant::Plant& p);

  // True in the one period a bcu_restart fault fires, or the watchdog ends a bcu_hang.
  bool restart_bcu();
  // The BCU's task does not run this period (bcu_hang, bcu_restarts.hpp).
  bool bcu_hung() const { return restarts_.hung(); }

  bool any() const { return !faults_.empty(); }
  bool active(std::size_t i) const { return active_[i]; }
  // Start time of the earliest fault (infinity if none).
  double first_start_s() const;

  struct Counts {
    std::uint64_t readings_changed = 0, frames_dropped = 0, frames_delayed = 0, frames_duplicated = 0,
                  frames_reordered = 0, frames_corrupted = 0, restarts = 0;
  };
  const Counts& counts() const { return counts_; }

 private:
  struct Held {
    std::uint64_t release_period;
    bool after;  // released after the period's fresh frames (reordering)
    abs_can_frame_t frame;
  };
  std::vector<abs_can_frame_t> bus(const std::vector<abs_can_frame_t>& in, bool to_bcu, std::deque<Held>& q);
  bool matches(const FaultConfig& f, const abs_can_frame_t& fr, bool to_bcu) const;
  double uniform01();
  double gaussian();

  std::vector<FaultConfig> faults_;
  std::vector<bool> active_, was_active_;
  std::vector<bool> burst_bad_;  // frame_loss with burst_*: the Gilbert-Elliott channel is in its bad state
  std::vector<std::array<double, abs_plant::kMaxWheels>> frozen_;  // sensor_stuck without value: values at onset
  double dt_;
  double t_ = 0.0;  // the period's time (s since brake application), for sensor_drift
  std::uint64_t period_ = 0;
  std::uint64_t rng_;
  std::deque<Held> q_bcu_, q_plant_;
  BcuRestartSchedule restarts_;
  Counts counts_;
};

}  // namespace abs_hil
