// A scenario's controller settings as the firmware's parameter set: the one
// mapping abs-sim, abs-plant and abs-bcu use (docs/scenarios.md "[controller]").
#pragma once

#include <string>

#include "abs_hil/scenario.hpp"

extern "C" {
#include "abs/bcu.h"
}

namespace abs_hil {

// Maps a scenario onto the firmware's parameters: the nominal model is the
// scenario's aircraft, the nominal runway its first segment (the runway
// condition the crew declares, as the paper's Table 1 assumes), the gains the
// firmware defaults overridden by [controller] numbers. Throws
// abs_hil::ScenarioError naming the key when a value is refused.
abs_bcu_params_t bcu_params_from_scenario(const Scenario& sc, const std::string& algorithm);

}  // namespace abs_hil
