// In-process closed loop: the real firmware and the plant in one process, with
// every signal going through the project's codec exactly as on the bus.
#pragma once

#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>

#include <functional>

#include "abs_hil/bus_nodes.hpp"
#include "abs_hil/faults.hpp"
#include "abs_hil/scoring.hpp"
#include "abs_plant/abs_plant.hpp"

extern "C" {
#include "abs/bcu.h"
}

namespace abs_hil {

// Maps a scenario onto the firmware's parameters: the nominal model is the
// scenario's aircraft, the nominal runway its first segment (the runway
// condition the crew declares, as the paper's Table 1 assumes), the gains the
// firmware defaults overridden by [controller] numbers. Throws
// abs_plant::ScenarioError naming the key when a value is refused.
abs_bcu_params_t bcu_params_from_scenario(const abs_plant::Scenario& sc, const std::string& algorithm);

// What RunOptions::on_period sees after each period's BCU step.
struct PeriodView {
  uint64_t k;                        // period index
  const abs_plant::PlantState& st;   // plant state at the start of the period
  const abs_bcu_t& bcu;
  const PlantNodes& nodes;
  const abs_can_frame_t* bcu_out;    // frames the BCU produced this period
  uint16_t n_out;
  const FaultInjector& faults;
};

struct RunOptions {
  std::string algorithm;        // empty: the scenario's
  std::ostream* trace = nullptr;  // CSV trace, one row every trace_every periods
  int trace_every = 1;
  int substeps = 0;             // 0: the scenario's minimum RK4 sub-steps
  bool progress = false;        // print progress to stderr
  std::function<void(const PeriodView&)> on_period;  // called every period (tests)
};

RunRecord run_in_process(const abs_plant::Scenario& sc, const RunOptions& opt);

}  // namespace abs_hil
