// The plant's configuration (SPEC section 2): the aircraft, the runway, the
// sensors, the integration and the pilot's pedal. Physics only: the scenario
// files that fill it, the controller settings and the injected faults belong
// to the harness (hil/include/abs_hil/scenario.hpp).
#pragma once

#include <cstdint>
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
  // [pilot.caution_response]: the crew's loss-of-braking drill. When the BCU
  // reports a channel MANUAL with the caution lit (or has gone silent) and
  // still does reaction_s later, the pilot releases the pedal for release_s and
  // then keeps it at or below max_demand_pa until anti-skid has been back for
  // reaction_s (docs/scenarios.md, abs_hil::ReactingPilot). max_demand_pa < 0:
  // the technique of the runway condition reported to the crew (the harness's
  // table, abs_hil::technique_demand_pa).
  double caution_reaction_s = 1.0;
  double caution_max_demand_pa = -1.0;
  double caution_release_s = 0.5;  // the pedal released this long before the technique's pedal
};

/// The pedal demand (Pa) at time t_s after brake application.
double pilot_demand(const PilotConfig& pilot, double t_s);

/// What the plant is built from (the plant's part of a scenario).
struct PlantConfig {
  std::string name = "reference";
  double v0 = 80.0;               // m/s at brake application
  double t_max = 300.0;           // s
  AircraftParams aircraft;
  std::vector<RunwaySegment> runway{RunwaySegment{}};
  SensorConfig sensors;
  SimulationConfig simulation;
  PilotConfig pilot;
  std::string source_path;        // file it came from ("" if built in code)
  std::string aircraft_file;      // parameter file that supplied the aircraft defaults
};

/// The reference configuration (dry runway, reference aircraft, full pedal).
PlantConfig reference_plant_config();

/// Path of the shipped reference aircraft parameter file (compile definition).
std::string reference_aircraft_path();

/// One numeric [aircraft] key of the parameter files: its field, the range the
/// loader accepts (lo_open / hi_open: that end is excluded) and its unit. One
/// table in plant_config.cpp; the scenario loader (hil) and the FMU (plant_host/fmu) check values with it.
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

/// Runway segment under position s_m (segments are sorted by from_m).
const RunwaySegment& segment_at(const PlantConfig& config, double s_m);

}  // namespace abs_plant
