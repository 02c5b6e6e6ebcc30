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

}  // namespace abs_plant
