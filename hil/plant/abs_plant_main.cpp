// abs-plant: the plant on its own loop, playing the RDU, EMAC and cockpit
// nodes, over SocketCAN, LCM or SLCAN (docs/hil.md). This file is its command
// line; the run is abs_plant_proc::run (plant_process.cpp), the closed loop
// of abs-sim (abs_hil::run_closed_loop) with a bus link.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "plant_process.hpp"

namespace {

const char* kProg = "abs-plant";

int usage() {
  std::fprintf(stderr,
               "usage: abs-plant SCENARIO.toml [--algorithm NAME] [--transport lcm|socketcan] [--iface vcan0]\n"
               "                 [--lcm-url URL] [--channel ABS_CAN] [--mode lockstep|realtime]\n"
               "                 [--json FILE] [--trace FILE.csv] [--trace-every N] [--summary FILE]\n"
               "                 [--timing FILE] [--substeps N] [--timeout-ms N] [--ready-timeout-ms N]\n"
               "                 [--telemetry-url URL] [--no-state] [--rt-priority N] [--guard-us N] [--progress]\n"
               "                 [--spin-us N] [--answer-spin-us N] [--cpu N] [--free-running]\n"
               "  --free-running (real time): no HIL_TICK/HIL_ACK, for a BCU that knows nothing of the harness\n"
               "  (a DSP on can0, abs-bcu --no-harness); timing judged from BCU_CMD's Echo and BCU_STATUS\n"
               "  --pil-params: first send the scenario's BCU parameter set (PIL_PARAM frames, docs/dsp.md) to a\n"
               "  target BCU that has no scenario loader (the Cortex-M4F processor in the loop)\n"
               "  real time: sleeps to each deadline and blocks for the answer; --spin-us N spins the last N us\n"
               "  before each send and --answer-spin-us N up to N us for the answer (default 0: spinning burns\n"
               "  the CPU share a shared host gives, docs/performance.md); --cpu N pins it to CPU N (-1: not pinned);\n"
               "  --rt-priority 81 (SCHED_FIFO) is above abs-bcu's 80: on a shared CPU the plant takes the answer\n"
               "  the moment it arrives, before the BCU publishes its telemetry\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  abs_plant_proc::Options o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "%s: %s needs a value\n", kProg, a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (abs_proc::parse_bus_option(kProg, argc, argv, i, o.bus)) continue;
    if (a == "--algorithm") o.algorithm = value();
    else if (a == "--json") o.json = value();
    else if (a == "--trace") o.trace = value();
    else if (a == "--trace-every") o.trace_every = std::atoi(value().c_str());
    else if (a == "--summary") o.summary_file = value();
    else if (a == "--timing") o.timing_file = value();
    else if (a == "--substeps") o.substeps = std::atoi(value().c_str());
    else if (a == "--timeout-ms") o.timeout_ms = std::atoi(value().c_str());
    else if (a == "--ready-timeout-ms") o.ready_timeout_ms = std::atoi(value().c_str());
    else if (a == "--telemetry-url") o.telemetry_url = value();
    else if (a == "--state-channel") o.state_channel = value();
    else if (a == "--bcu-channel") o.bcu_channel = value();
    else if (a == "--no-state") o.publish_state = false;
    else if (a == "--rt-priority") o.rt_priority = std::atoi(value().c_str());
    else if (a == "--guard-us") o.guard_us = std::atol(value().c_str());
    else if (a == "--spin-us") o.spin_us = std::atol(value().c_str());
    else if (a == "--answer-spin-us") o.answer_spin_us = std::atol(value().c_str());
    else if (a == "--cpu") o.cpu = std::atoi(value().c_str());
    else if (a == "--progress") o.progress = true;
    else if (a == "--free-running") o.free_running = true;
    else if (a == "--pil-params") o.pil_params = true;
    else if (a == "-h" || a == "--help") { usage(); return 0; }
    else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "%s: unknown option %s\n", kProg, a.c_str()); return usage(); }
    else if (o.scenario.empty()) o.scenario = a;
    else return usage();
  }
  if (o.scenario.empty()) return usage();
  if (!abs_proc::check_bus_options(kProg, o.bus)) return 2;
  if (o.trace_every < 1 || o.substeps < 0 || o.timeout_ms < 1) {
    std::fprintf(stderr, "%s: bad numeric option\n", kProg);
    return 2;
  }
  if (o.free_running && o.bus.lockstep()) {
    std::fprintf(stderr, "%s: --free-running needs --mode realtime (a free-running BCU has no lockstep)\n", kProg);
    return 2;
  }
  abs_proc::install_signals();
  return abs_plant_proc::run(o);
}
