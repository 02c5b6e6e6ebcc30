// The plant process behind abs-plant: the closed loop of abs_hil
// (run_closed_loop) with a bus link that carries the period's frames over
// SocketCAN, LCM or SLCAN to a BCU in another process or on a target.
#pragma once

#include <string>

#include "../bcu/process_common.hpp"

namespace abs_plant_proc {

// abs-plant's command line, parsed (hil/plant/abs_plant_main.cpp).
struct Options {
  abs_proc::BusOptions bus;
  std::string scenario, algorithm, json, trace, summary_file, timing_file, telemetry_url;
  std::string write_bcu_params;  // --write-bcu-params FILE: write the scenario's BCU parameter file, run nothing
  std::string state_channel = "ABS_PLANT", bcu_channel = "ABS_BCU";
  int trace_every = 1, substeps = 0, timeout_ms = 500, ready_timeout_ms = 5000, rt_priority = 81;
  long guard_us = -1, spin_us = 0, answer_spin_us = 0;  // guard_us < 0: a quarter period
  int cpu = -1;
  bool progress = false, publish_state = true, free_running = false, pil_params = false;
};

// Runs the plant process; returns its exit status (docs/hil.md): 0 stopped,
// 1 not stopped, 2 bad input or an output not written, 3 transport, 4 no BCU,
// 5 the run failed, 130 interrupted.
int run(const Options& o);

// --write-bcu-params: the BCU parameter file the rig gives the scenario's BCU
// (abs_hil::bcu_config_from_scenario; what abs-bcu is started with), written
// to o.write_bcu_params. 0 written, 2 the scenario or the file refused (a
// bcu_hang: a BCU process does not stop its own task).
int write_bcu_params(const Options& o);

}  // namespace abs_plant_proc
