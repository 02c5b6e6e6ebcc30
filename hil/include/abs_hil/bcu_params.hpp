// A scenario's BCU as the firmware's parameter set: the one mapping abs-sim
// and abs-plant use (docs/bcu-params.md, docs/scenarios.md "[controller]").
#pragma once

#include <string>

#include "abs_hil/bcu_config.hpp"
#include "abs_hil/scenario.hpp"

namespace abs_hil {

// The BCU parameter set the rig gives a scenario's BCU: the scenario's BCU
// parameter file ([controller] parameters, else the reference), its
// [controller] overrides (algorithm, slip reference, declared runway, gains),
// what the aircraft tells the BCU at the stop (the flight's mass and centre of
// gravity, mass_error; the brake gain and wheel radius only with their
// *_error), the period of [simulation], and the bcu_restart times as test
// hooks. Never the runway: a BCU without a declared runway keeps its file's.
// Throws abs_hil::ScenarioError naming the scenario's key when a value is refused.
BcuConfig bcu_config_from_scenario(const Scenario& sc, const std::string& algorithm);

// bcu_firmware_params of bcu_config_from_scenario.
abs_bcu_params_t bcu_params_from_scenario(const Scenario& sc, const std::string& algorithm);

}  // namespace abs_hil
