// Scenario files (SPEC section 8) and the reference aircraft (SPEC section 2).
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "abs_plant/tyre.hpp"

namespace abs_plant {

constexpr int kMaxWheels = 4;

/// Reference 12 t UAV (SPEC section 2 table). Field defaults equal
/// plant_host/params/reference_aircraft.toml; SI units throughout.
struct AircraftParams {
  double mass = 12000.0;          // m, kg
  double g = 9.81;                // m/s^2
  double rho = 1.225;             // kg/m^3
  double cy = 0.25;               // lift coefficient C_y
  double sy = 50.0;               // lift area S_y, m^2
  double cx = 0.05;               // drag coefficient C_x
  double sx = 50.0;               // drag area S_x, m^2
  double ti = 1500.0;             // residual thrust at V = 0, N
  double kt = -10.0;              // thrust slope, N s/m (T_0 = T_i + k_t V)
  double mu_r = 0.02;             // nose wheel rolling friction coefficient
  double a = 0.6;                 // main gear to CG, m
  double b = 5.4;                 // nose gear to CG, m
  double hc = 1.4;                // CG height, m
  double ht = 1.2;                // thrust line to CG, m
  int n_wheels = 2;               // main wheels, one EMA brake each (1..4)
  double wheel_radius = 0.35;     // R_g, m
  double wheel_inertia = 3.0;     // J_w, kg m^2
  double wheel_damping = 0.5;     // B_w, N m s
  double kb = 2.5e-3;             // K_b, N m / Pa
  double cb = 5.0e9;              // c_b, Pa / m
  double l0 = 2.0e-4;             // L_0, m per motor revolution
  double w_max = 1000.0;          // motor speed limit, rad/s
  double p_max = 10.0e6;          // P_max, Pa
  double tau_m = 0.005;           // EMAC speed-loop time constant, s
  double stop_speed = 0.5;        // run counts as stopped below this, m/s
  double x_max = 2.0e-3;          // screw stroke, m; derived: p_max / cb
};

struct RunwaySegment {
  double from_m = 0.0;            // start of segment, m from brake application
  TyreModel tyre;
  std::string name;
};

struct ControllerConfig {
  std::string algorithm = "nsmcr";  // pid qlf blf bsmc nsmc nsmcf nsmcr
  bool lambda_auto = false;         // lambda_d = "auto": the BCU finds the peak (lambda_d, lambda_p unused)
  std::string declared_runway;      // "" (the true first segment) | dry | wet | icy: the BCU's nominal tyre
  double lambda_d = 0.12;
  double lambda_p = 0.17;
  std::map<std::string, double> numbers;  // optional tuning, validated by the firmware
};

struct SensorChannelConfig {
  double noise_std = 0.0;         // Gaussian noise, signal units
  double quant_step = 0.0;        // quantisation step, signal units (0 = none)
  int delay_periods = 0;          // delay in BCU periods (0..kMaxSensorDelay)
  double dropout = 0.0;           // probability per period that the reading is invalid
};

constexpr int kMaxSensorDelay = 100;

struct SensorConfig {
  SensorChannelConfig wheel_speed;   // rad/s
  SensorChannelConfig ground_speed;  // m/s
  SensorChannelConfig pressure;      // Pa
  SensorChannelConfig accel;         // m/s^2 (longitudinal acceleration)
  std::uint64_t seed = 1;
};

struct SimulationConfig {
  double bcu_period_s = 0.001;
  int substeps = 4;               // minimum RK4 sub-steps per BCU period
};

/// One point of a [pilot] profile: the pedal demand at a time after brake application.
struct PilotPoint {
  double t_s = 0.0;
  double demand_pa = 0.0;
};

struct PilotConfig {
  double demand_pa = 10.0e6;      // default: aircraft p_max
  double apply_time_s = 0.0;      // demand is zero before this time
  // [pilot] profile: piecewise-linear demand, zero before the first point, held
  // after the last; times strictly increase. When not empty it replaces
  // demand_pa and apply_time_s.
  std::vector<PilotPoint> profile;
};

/// The pedal demand (Pa) at time t_s after brake application.
double pilot_demand(const PilotConfig& pilot, double t_s);

/// One [[fault]] entry (docs/scenarios.md); applied by abs_hil::FaultInjector.
struct FaultConfig {
  std::string kind;               // one of fault_kinds()
  double start_s = 0.0;           // s after brake application
  double duration_s = 0.0;        // s; 0 = until the end of the run
  std::string signal = "wheel_speed";  // sensor_*: wheel_speed | ground_speed | pressure
  int wheel = -1;                 // wheel index, -1 = every wheel
  bool has_value = false;         // sensor_stuck: value given (else frozen at onset)
  double value = 0.0;             // sensor_stuck value, signal units
  double noise_std = 0.0;         // sensor_noise, signal units
  int bit = 0;                    // sensor_bitflip / frame_corrupt: bit of the raw signal / frame
  double probability = 1.0;       // sensor_dropout, frame_*: probability per reading / frame
  std::string frame = "all";      // frame_*: rdu | emac_fb | demand | cmd | status | all
  int delay_periods = 1;          // frame_delay
  double fraction = 0.1;          // emac_saturation: motor-speed limit as a fraction of w_max
  double patch_from_m = 0.0;      // runway_patch: [patch_from_m, patch_to_m)
  double patch_to_m = 0.0;
  TyreModel tyre;                 // runway_patch friction (Burckhardt c1 c2 c3)
};

/// Fault kinds accepted in [[fault]] (one table in scenario.cpp).
const std::vector<std::string>& fault_kinds();

struct Scenario {
  std::string name = "reference";
  double v0 = 80.0;               // m/s at brake application
  double t_max = 300.0;           // s
  AircraftParams aircraft;
  std::vector<RunwaySegment> runway{RunwaySegment{}};
  ControllerConfig controller;
  SensorConfig sensors;
  SimulationConfig simulation;
  PilotConfig pilot;
  std::vector<FaultConfig> faults;  // [[fault]] entries, empty = fault-free
  std::string source_path;        // scenario file it came from ("" if built in code)
  std::string aircraft_file;      // parameter file that supplied the defaults
};

/// One-line error naming the file, the dotted key and what is allowed.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

/// Reads the reference aircraft file, then the scenario and its overrides.
Scenario load_scenario(const std::string& path);

/// Built-in reference scenario (dry runway, no file), equal to an empty file.
Scenario reference_scenario();

/// Path of the shipped reference aircraft parameter file (compile definition).
std::string reference_aircraft_path();

/// One numeric [aircraft] key of the parameter files: its field, the range the
/// loader accepts (lo_open / hi_open: that end is excluded) and its unit. One
/// table in scenario.cpp; the FMU (plant_host/fmu) checks its parameters with it.
struct AircraftKeyInfo {
  const char* key;
  double AircraftParams::*field;
  double lo, hi;
  bool lo_open, hi_open;
  const char* unit;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
};

/// Every numeric [aircraft] key (n_wheels, an integer in [1, kMaxWheels], is not in it).
const std::vector<AircraftKeyInfo>& aircraft_keys();

/// Names of the optional numeric controller keys (one table in scenario.cpp).
const std::vector<std::string>& controller_number_keys();

/// Allowed controller algorithms.
const std::vector<std::string>& controller_algorithms();

/// Runway segment under position s_m (segments are sorted by from_m).
const RunwaySegment& segment_at(const Scenario& scenario, double s_m);

}  // namespace abs_plant
