// Real-time aircraft + wheel + tyre + EMA plant (SPEC section 2).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "abs_plant/plant_config.hpp"
#include "abs_plant/tyre.hpp"

namespace abs_plant {

/// Below this ground speed the slip denominator is held at v_eps, so slip stays
/// finite down to standstill: lambda = (V - R w) / max(V, v_eps).
constexpr double kSlipSpeedEps = 0.5;  // m/s

/// Hard cap on RK4 sub-steps per BCU period.
constexpr int kMaxSubsteps = 256;

/// Solution of the vertical and pitch balance of eq. (1).
struct LoadSolution {
  double N_m = 0.0;     // load per main wheel, N (>= 0)
  double N_n = 0.0;     // nose wheel load, N (>= 0)
  double lift = 0.0;    // F_y, N
  double drag = 0.0;    // F_x, N
  double thrust = 0.0;  // T_0, N
};

/// Wheel loads for ground speed V and the sum over main wheels of their
/// friction coefficients (total main-gear braking force = mu_sum * N_m):
///   n N_m + N_n = m g - F_y
///   n N_m a + T_0 h_t + (mu_sum N_m + mu_r N_n) h_c - N_n b = 0
/// Loads are clamped at zero (nose lift-off puts all remaining weight on the mains).
LoadSolution solve_loads(const AircraftParams& p, double V, double mu_sum);

struct WheelState {
  double w = 0.0;           // wheel speed, rad/s
  double x = 0.0;           // screw position, m
  double P = 0.0;           // brake pressure c_b x, Pa
  double w_act = 0.0;       // motor speed reached by the EMAC, rad/s
  double w_cmd = 0.0;       // motor command held by the EMAC, rad/s
  double N_m = 0.0;         // wheel load, N
  double slip = 0.0;        // lambda
  double mu = 0.0;          // friction coefficient
  double F_f = 0.0;         // tyre friction force, N
  double lambda_dot = 0.0;  // true d lambda / dt, 1/s
  double P_dot = 0.0;       // d P / dt, Pa/s
};

struct PlantState {
  double t = 0.0;           // s
  double V = 0.0;           // ground speed, m/s
  double s = 0.0;           // position from brake application, m
  double ax = 0.0;          // dV/dt, m/s^2
  int n_wheels = 0;
  std::array<WheelState, kMaxWheels> wheel{};
  double N_n = 0.0;         // nose load, N
  double F_n = 0.0;         // nose rolling friction, N
  double lift = 0.0;        // N
  double drag = 0.0;        // N
  double thrust = 0.0;      // N
  int segment = 0;          // index of the runway segment under the aircraft
  double demand_pa = 0.0;   // pilot pedal demand at t ([pilot], abs_plant::pilot_demand), Pa
  int substeps_last = 0;    // RK4 sub-steps used in the last period
  // Energy bookkeeping: integrals of force * V dt since reset, J.
  double work_friction = 0.0;  // main-wheel tyre friction
  double work_drag = 0.0;      // aerodynamic drag
  double work_rolling = 0.0;   // nose rolling friction
  double work_thrust = 0.0;    // residual thrust (energy added)
  double kinetic_energy = 0.0; // 0.5 m V^2 (translation), J
};

/// What the BCU sees: after delay, noise, quantisation and dropout.
struct SensorReadings {
  double t = 0.0;
  int n_wheels = 0;
  std::array<double, kMaxWheels> wheel_speed_radps{};
  std::array<bool, kMaxWheels> wheel_speed_valid{};
  double ground_speed_mps = 0.0;
  bool ground_speed_valid = true;
  std::array<double, kMaxWheels> pressure_pa{};
  std::array<bool, kMaxWheels> pressure_valid{};
  double accel_mps2 = 0.0;
  bool accel_valid = true;
  double brake_demand_pa = 0.0;   // pilot pedal demand (exact)
  // The weight-on-wheels switch (1 closed, 0 open; the plant has no airborne
  // phase, so 1): a signal the harness's faults can stick or drop.
  double weight_on_wheels = 1.0;
  bool weight_on_wheels_valid = true;
  // The EMAC's motor held short of its command by a speed limit or an end stop
  // (the EMAC_FB saturated flag; not a sensor, so never delayed or noisy).
  std::array<bool, kMaxWheels> motor_limited{};
  // The EMAC_FB EmacFault flag forced on or off (the plant's EMACs report a
  // fault only on their own pedal path; the harness's status faults set these).
  std::array<bool, kMaxWheels> emac_fault_on{};
  std::array<bool, kMaxWheels> emac_fault_off{};
};

class Plant {
 public:
  static constexpr int kMaxStates = 2 + 3 * kMaxWheels + 4;
  using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStates, 1>;

  explicit Plant(const PlantConfig& config);

  /// Back to brake application: V = v0, wheels free rolling, brakes open, t = 0.
  void reset();

  /// Zero-order hold: the EMAC keeps the last command. Non-finite commands are
  /// ignored (the EMAC rejects the frame and holds), and counted.
  void set_motor_command(int wheel, double w_m_radps);

  /// Integrates one BCU period with RK4 sub-steps (see substeps_for()).
  void step(double dt_s);

  const PlantState& state() const { return state_; }
  const PlantConfig& config() const { return config_; }

  /// Applies the sensor models to the recorded history.
  SensorReadings measure();

  /// Sub-step count the plant would use for a period dt_s from the current state:
  /// max(substeps, ceil(dt * stiffness / 2)), capped at kMaxSubsteps.
  int substeps_for(double dt_s) const;

  int rejected_commands() const { return rejected_commands_; }

  /// Injected actuator and runway faults (hil/include/abs_hil/faults.hpp).
  /// The EMAC's motor-speed limit of one wheel (saturation), default w_max.
  void set_motor_limit(int wheel, double w_max_radps);
  /// A stuck actuator: the screw and the motor do not move, whatever the command.
  void set_actuator_stuck(int wheel, bool stuck);
  /// A runway patch [from_m, to_m) with its own tyre-runway friction, taking
  /// precedence over the segments while set; clear with clear_runway_patch().
  void set_runway_patch(double from_m, double to_m, const TyreModel& tyre);
  void clear_runway_patch();
  /// The pilot keeps the pedal at or below this from now on (the reacting pilot
  /// of [pilot.caution_response]); infinity: the profile as written.
  void set_demand_limit(double pa);

 private:
  struct Segment {
    double from_m;
    TyreModel tyre;
  };
  struct Aux;  // per-evaluation detail, used to fill PlantState

  void derivatives(const StateVector& y, StateVector& dy, Aux* aux) const;
  int segment_index(double s) const;
  void enforce_limits(StateVector& y) const;
  void fill_state();
  void record_sensor_sample();

  // Deterministic RNG (splitmix64 seeding, xoshiro256**), Box-Muller normals.
  double uniform01();
  double gaussian();

  PlantConfig config_;
  AircraftParams p_;
  int n_ = 0;
  std::vector<Segment> segments_;
  double max_slope_ = 0.0;
  double inv_mass_ = 0.0, inv_inertia_ = 0.0, inv_tau_m_ = 0.0, screw_lead_ = 0.0;

  StateVector y_;
  std::array<double, kMaxWheels> cmd_{};
  PlantState state_;
  int rejected_commands_ = 0;
  std::array<double, kMaxWheels> w_lim_{};
  std::array<bool, kMaxWheels> stuck_{};
  bool patch_on_ = false;
  double demand_limit_pa_ = 1e300;  // set_demand_limit
  double patch_from_ = 0.0, patch_to_ = 0.0;
  TyreModel patch_tyre_;

  // Sensor delay lines: newest sample at head_, ring of kRing periods.
  static constexpr int kRing = 128;
  struct Sample {
    std::array<double, kMaxWheels> w;
    std::array<double, kMaxWheels> P;
    double V;
    double ax;
  };
  std::array<Sample, kRing> history_{};
  int head_ = 0;
  std::array<std::uint64_t, 4> rng_{};
  bool have_spare_ = false;
  double spare_ = 0.0;
  SensorReadings last_{};
};

}  // namespace abs_plant
