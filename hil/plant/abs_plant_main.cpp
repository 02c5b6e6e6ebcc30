// abs-plant: the plant on its own loop, playing the RDU, EMAC and cockpit
// nodes, over SocketCAN, LCM or SLCAN (docs/hil.md). This file is its command
// line (CLI11); the run is abs_plant_proc::run (plant_process.cpp), the closed loop
// of abs-sim (abs_hil::run_closed_loop) with a bus link.
#include <cstdint>
#include <cstdio>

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
               "       abs-plant SCENARIO.toml --write-bcu-params FILE [--algorithm NAME]\n"
               "  --write-bcu-params: write the BCU parameter file of the scenario's BCU (docs/bcu-params.md),\n"
               "  the one abs-bcu is started with, and exit\n"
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
  CLI::App app{"abs-plant"};
  abs_proc::keep_last_value(app);
  abs_proc::add_bus_options(app, o.bus);
  app.add_option("scenario", o.scenario);
  app.add_option("--algorithm", o.algorithm);
  app.add_option("--json", o.json);
  app.add_option("--trace", o.trace);
  app.add_option("--trace-every", o.trace_every);
  app.add_option("--summary", o.summary_file);
  app.add_option("--timing", o.timing_file);
  app.add_option("--substeps", o.substeps);
  app.add_option("--timeout-ms", o.timeout_ms);
  app.add_option("--ready-timeout-ms", o.ready_timeout_ms);
  app.add_option("--telemetry-url", o.telemetry_url);
  app.add_option("--state-channel", o.state_channel);
  app.add_option("--bcu-channel", o.bcu_channel);
  app.add_flag("--no-state", [&o](std::int64_t) { o.publish_state = false; });
  app.add_option("--rt-priority", o.rt_priority);
  app.add_option("--guard-us", o.guard_us);
  app.add_option("--spin-us", o.spin_us);
  app.add_option("--answer-spin-us", o.answer_spin_us);
  app.add_option("--cpu", o.cpu);
  app.add_flag("--progress", o.progress);
  app.add_flag("--free-running", o.free_running);
  app.add_flag("--pil-params", o.pil_params);
  app.add_option("--write-bcu-params", o.write_bcu_params);
  if (const int rc = abs_proc::parse_command_line(app, argc, argv, kProg, usage); rc >= 0) return rc;
  if (o.scenario.empty()) return usage();
  if (!o.write_bcu_params.empty()) return abs_plant_proc::write_bcu_params(o);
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
