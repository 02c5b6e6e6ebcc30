// Ideal braking reference (SPEC section 6): every main wheel held exactly at the
// peak friction of the runway segment under the aircraft, load transfer included.
#pragma once

#include "abs_plant/plant_config.hpp"

namespace abs_plant {

struct OracleResult {
  bool stopped = false;     // V fell below the stop speed before t_max
  double distance_m = 0.0;  // from brake application to the stop speed (interpolated)
  double time_s = 0.0;
  double mean_decel_mps2 = 0.0;
};

/// Same RK4 step and sub-step count as the plant's minimum (bcu_period_s, substeps).
OracleResult oracle_run(const PlantConfig& config);

double oracle_distance(const PlantConfig& config);

/// The actuator bound (docs/performance.md, "The actuator bound"): a lower
/// bound on the stop of any controller with this actuator, true friction known.
/// Every main wheel starts free-rolling at brake application; its brake torque
/// is at most K_b times reachable_pressure(t), and its friction at most the
/// peak of the segment under the aircraft. The wheel is integrated with that
/// torque until its slip reaches the segment's peak slip, then held there while
/// the torque suffices (more torque gives more slip, and more slip more
/// friction, below the peak). RK4, with the plant's sub-steps or more while the
/// wheel is integrated, one step a period while it is held. Its distance is at
/// least the oracle's.
OracleResult actuator_bound_run(const PlantConfig& config);

double actuator_bound_distance(const PlantConfig& config);

/// The highest brake pressure (Pa) any command sequence gives t_s after brake
/// application: the motor commanded to w_max from the pedal's first demand
/// (its speed loop a first-order lag tau_m), the screw's travel c_b L_0 / 2 pi
/// per radian, capped at p_max and at the highest demand so far (the BCU never
/// commands above the pedal). max_demand_pa and demand_start_s describe the
/// pedal up to t_s (demand_start_s < 0: not yet pressed).
double reachable_pressure(const AircraftParams& p, double t_s, double demand_start_s, double max_demand_pa);

}  // namespace abs_plant
