// Scenario files (SPEC section 8, docs/scenarios.md): the harness's view of a
// run. A scenario is the plant's configuration (abs_plant::PlantConfig: the
// aircraft, runway, sensors, integration, pilot) plus what only the harness
// knows: the controller settings that become the firmware's parameters
// (abs_hil::bcu_params_from_scenario) and the [[fault]] entries the fault
// injector applies. The plant library never sees this type's extra fields.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "abs_plant/plant_config.hpp"
#include "abs_hil/bcu_config.hpp"
#include "abs_hil/bcu_restarts.hpp"
#include "abs_hil/config_error.hpp"

namespace abs_hil {

// The BCU's configuration: its parameter file (docs/bcu-params.md) and what the
// scenario's [controller] overrides of it. abs_hil::bcu_config_from_scenario
// resolves the two, with what the aircraft tells the BCU, into the set a BCU
// process is given.
struct ControllerConfig {
  std::string parameters;            // the BCU parameter file: [controller] parameters, else the reference's
  BcuConfig file;                    // ... as read
  std::string algorithm = "nsmcr";   // the file's, else [controller] algorithm
  bool lambda_auto = false;          // the file's, else [controller] lambda_d = "auto"
  double lambda_d = 0.12;
  double lambda_p = 0.17;
  std::string declared_runway;       // the runway the crew declares: dry | wet | icy ("" = none: the BCU keeps its file's)
  int n_wheels = 0;                  // [controller] n_wheels: the BCU's wheel count (0 = the file's)
  std::map<std::string, double> numbers;  // [controller] tuning keys, over the file's [gains]
  // What the BCU is told against the aircraft (a parameter mismatch): its mass
  // is the aircraft's times (1 + mass_error); a brake gain or wheel radius
  // error given makes the BCU's the aircraft's times (1 + error), over the file's.
  double mass_error = 0.0;
  std::optional<double> brake_gain_error;
  std::optional<double> wheel_radius_error;
};

/// One [[fault]] entry (docs/scenarios.md); applied by abs_hil::FaultInjector.
struct FaultConfig {
  std::string kind;               // one of fault_kinds()
  double start_s = 0.0;           // s after brake application
  double duration_s = 0.0;        // s; 0 = until the end of the run
  std::string signal = "wheel_speed";  // sensor_*: wheel_speed | ground_speed | pressure
  int wheel = -1;                 // wheel index, -1 = every wheel
  bool has_value = false;         // sensor_stuck: value given (else frozen at onset)
  double value = 0.0;             // sensor_stuck value, signal units
  double noise_std = 0.0;         // sensor_noise, sensor_stuck (a freeze with noise), signal units
  double bias = 0.0;              // sensor_bias: added to the reading, signal units
  double gain = 1.0;              // sensor_gain: the reading multiplied by it
  double rate = 0.0;              // sensor_drift: added to the reading per s since start, signal units / s
  int level = 0;                  // sensor_stuck_bit: the value (0 or 1) the bit is stuck at
  int bit = 0;                    // sensor_bitflip / sensor_stuck_bit / frame_corrupt: bit of the raw signal / frame
  double probability = 1.0;       // sensor_dropout, frame_*: probability per reading / frame
  // frame_loss as a Gilbert-Elliott channel: per period the channel enters its
  // bad state with burst_enter and leaves it with burst_leave; frames are lost
  // (with probability) only in the bad state. 0: independent losses.
  double burst_enter = 0.0;
  double burst_leave = 0.0;
  std::string frame = "all";      // frame_*: rdu | emac_fb | demand | cmd | status | all
  int delay_periods = 1;          // frame_delay
  double fraction = 0.1;          // emac_saturation: motor-speed limit as a fraction of w_max
  double patch_from_m = 0.0;      // runway_patch: [patch_from_m, patch_to_m)
  double patch_to_m = 0.0;
  abs_plant::TyreModel tyre;      // runway_patch friction (Burckhardt c1 c2 c3)
};

/// Fault kinds accepted in [[fault]] (one table in scenario.cpp).
const std::vector<std::string>& fault_kinds();

/// Whether fault f is active in the period that starts at t_s (abs_hil::fault_window_active).
bool fault_active(const FaultConfig& f, double t_s, double dt_s);

/// The bcu_restart and bcu_hang entries of faults, for abs_hil::BcuRestartSchedule.
std::vector<BcuTaskFault> bcu_task_faults(const std::vector<FaultConfig>& faults);

/// A scenario: the plant's configuration (the base) and the harness's own tables.
struct Scenario : abs_plant::PlantConfig {
  ControllerConfig controller;
  std::vector<FaultConfig> faults;  // [[fault]] entries, empty = fault-free
};

/// A refused scenario file: one line naming the file, the dotted key and what is allowed.
using ScenarioError = ConfigError;

/// Reads the reference aircraft file, then the scenario and its overrides.
Scenario load_scenario(const std::string& path);

/// Built-in reference scenario (dry runway, no file), equal to an empty file.
Scenario reference_scenario();

/// Names of the optional numeric controller keys (one table in scenario.cpp).
const std::vector<std::string>& controller_number_keys();

/// Allowed controller algorithms.
const std::vector<std::string>& controller_algorithms();

}  // namespace abs_hil
