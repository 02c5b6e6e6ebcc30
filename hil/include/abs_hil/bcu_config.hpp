// A BCU parameter file (docs/bcu-params.md): the parameter set a BCU is
// flashed with, as TOML. abs-bcu and abs-replay-bcu are configured from one and
// from nothing else; the rig resolves a scenario's BCU into one
// (abs_hil::bcu_config_from_scenario, hil/include/abs_hil/bcu_params.hpp) and
// abs-plant --write-bcu-params writes it for them. Nothing here knows the plant
// or the scenario: a BCU process links this and never the scenario loader.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "abs_hil/bcu_restarts.hpp"
#include "abs_hil/config_error.hpp"

extern "C" {
#include "abs/bcu.h"
}

namespace abs_hil {

struct BcuConfig {
  std::string source;                  // the file it was read from ("" = built in)
  std::string algorithm = "nsmcr";     // one of the firmware's abs_algorithm_name()
  int n_wheels = 2;                    // brakes wired to the BCU (1..4)
  double period_s = 0.001;             // the BCU period, s
  std::string declared_runway = "dry"; // the nominal tyre: Table 1's dry | wet | icy
  bool lambda_auto = false;            // lambda_d = "auto": the BCU finds the friction peak
  double lambda_d = 0.12;              // the fixed slip reference and its barrier
  double lambda_p = 0.17;
  std::map<std::string, double> model;  // [model] and [limits] values given; the rest: the firmware's defaults
  std::map<std::string, double> gains;  // [gains]: tuning keys (abs_hil::controller_keys()), the rest: defaults
  std::vector<double> restart_at_s;     // [test_hooks] restart_at_s: the rig's bcu_restart times (s after
                                        // brake application); not part of a flashed set
};

// One number of the BCU's model or limits: its key, its field of abs_bcu_params_t.
struct BcuModelKey {
  const char* table;  // "model" or "limits"
  const char* key;
  float abs_bcu_params_t::*top;      // a field of abs_bcu_params_t itself, or
  float abs_bcu_model_t::*model;     // ... of its model
  double lo, hi;                     // allowed (lo, hi]
  const char* meaning;
};
const std::vector<BcuModelKey>& bcu_model_keys();

// The reference aircraft's BCU parameter file (hil/bcu/params/reference.toml),
// equal to BcuConfig{} (tests/hil/test_bcu_config.cpp).
std::string reference_bcu_params_path();

// Reads a BCU parameter file; throws ConfigError naming the file and the key.
BcuConfig load_bcu_config(const std::string& path);

// The file's text: every value of c (the model's defaults written out), read
// back by load_bcu_config to the same parameter set, bit for bit.
std::string bcu_config_text(const BcuConfig& c, const std::string& header_comment);

// The firmware's parameter set of c. Throws ConfigError (c.source) when a gain
// is out of its range at c's period, or (naming refusal_key) when the firmware
// refuses the set.
abs_bcu_params_t bcu_firmware_params(const BcuConfig& c, const std::string& refusal_key = "");

// What a BCU process (abs-bcu, abs-replay-bcu) runs on: the parameter file at
// path, its command line's --algorithm (unless empty) and --set gains over it,
// the firmware's set of that and the restart times of its [test_hooks].
// Throws ConfigError naming the file (and "--set KEY" for a refused gain).
struct BcuProcessSetup {
  BcuConfig config;
  abs_bcu_params_t params;
  std::vector<BcuTaskFault> restarts;
};
BcuProcessSetup bcu_process_setup(const std::string& path, const std::string& algorithm,
                                  const std::map<std::string, double>& sets);

// The algorithm named, or a ConfigError naming file and key with the allowed names.
abs_algorithm_t bcu_algorithm(const std::string& name, const std::string& file, const std::string& key);

// Checks a tuning key and its value at period dt_s; throws ConfigError(file, blame_key).
void check_bcu_gain(const std::string& key, double v, double dt_s, const std::string& file,
                    const std::string& blame_key);

}  // namespace abs_hil
