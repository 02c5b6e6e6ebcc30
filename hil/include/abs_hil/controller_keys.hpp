// The one table of [controller] tuning keys (docs/scenarios.md): each key's
// allowed range and the fields of the firmware's abs_bcu_params_t
// (firmware/include/abs/bcu.h) it writes. The scenario loader takes the key
// names from it, abs_hil::bcu_params_from_scenario the ranges and fields;
// tests/unit/test_controller_keys.cpp checks it against the firmware (every
// range accepted by abs_bcu_init, every field written and nothing else) and
// against docs/scenarios.md. The algorithm names are the firmware's own
// (abs_algorithm_name).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

extern "C" {
#include "abs/bcu.h"
}

namespace abs_hil {

// One field of abs_bcu_params_t, by name, place and type.
struct ParamField {
  enum class Type { f32, periods_u16, flag };
  const char* name;    // its path in abs_bcu_params_t, e.g. "blf.c1"
  std::size_t offset;
  std::size_t size;
  Type type;           // f32: the value as float; periods_u16: seconds -> BCU periods; flag: v >= 0.5
};

struct ControllerKey {
  const char* key;
  double lo, hi;                         // allowed range (closed)
  bool lo_is_period;                     // lo is one BCU period (the range of a time in periods)
  std::vector<ParamField> fields;        // written for every algorithm but QLF
  std::vector<ParamField> qlf_fields;    // written for QLF; empty: the same as fields
  const char* meaning;
  const std::vector<ParamField>& fields_for(bool qlf) const { return qlf && !qlf_fields.empty() ? qlf_fields : fields; }
  double lo_for(double dt_s) const { return lo_is_period ? dt_s : lo; }
};

// Every key, in the order the loader lists them in its messages.
const std::vector<ControllerKey>& controller_keys();

// The entry of a key, or nullptr.
const ControllerKey* find_controller_key(const std::string& key);

// Writes v (already in range) into p's fields of key k for the algorithm.
void apply_controller_key(const ControllerKey& k, abs_bcu_params_t& p, double v, bool qlf, double dt_s);

}  // namespace abs_hil
