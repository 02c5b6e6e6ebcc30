// abs-plant: the plant (abs_plant::Plant) on its own loop, playing the RDU, EMAC
// and cockpit nodes with hil's PlantNodes (the frames abs-sim puts on its
// in-process bus), over SocketCAN or LCM.
//
// Per period, in the order run_in_process uses:
//   state -> stop check -> [faults: begin_period, plant] -> measure ->
//   [faults: sensors] -> sensor frames -> [faults: to_bcu] -> out (RDU_SENSOR_A
//   last, then HIL_TICK) -> BCU frames in (until HIL_ACK answers this period)
//   -> [faults: to_plant] -> PlantNodes::receive -> EMAC-held commands ->
//   Scorer::sample -> trace row -> Plant::step
//   The scenario's [[fault]] entries go through abs_hil::FaultInjector exactly
//   as in run_in_process; HIL_TICK and HIL_ACK bypass it (the harness's own
//   frames are never dropped or delayed). abs-bcu applies bcu_restart itself.
//   lockstep   waits for the ack; a timeout re-sends the period once, then fails
//   real time  sends on absolute deadlines, waits for the ack until a guard
//              before the next deadline; a later answer counts as a miss and its
//              commands apply from the next period (the EMAC holds the last one)
//   --free-running (real time, for a BCU that knows nothing of the harness:
//              a DSP, or abs-bcu --no-harness): no HIL_TICK is sent and no
//              HIL_ACK awaited; the BCU is up when its BCU_STATUS arrives; the
//              plant applies at the guard whatever valid BCU_CMD the EMACs hold
//              and judges the BCU's timing from its frames: BCU_CMD's Echo
//              (the RDU_SENSOR counter it answers) gives the command's age and
//              the sensor-to-command latency, BCU_STATUS's cadence the BCU clock
// Writes the JSON record (abs_hil::to_json), the summary, a trace CSV with
// run_in_process's columns (BCU-internal columns from the BCU's LCM telemetry,
// empty without it) and, in real time, timing.json.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <string>
#include <vector>

#include <lcm/lcm.h>

#include "../bcu/process_common.hpp"
#include "abs_hil/trace.hpp"
#include "abs_hil/closed_loop.hpp"
#include "abs_hil/rt_timing.hpp"

extern "C" {
#include "abs_lcm_bcu_telemetry_t.h"
#include "abs_lcm_plant_state_t.h"
#include "hal_linux/hal_linux.h"
}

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

struct TraceRow {
  uint64_t k;
  abs_plant::PlantState st;
  double held[4];
};

struct Telemetry {
  bool valid = false;
  int32_t seq = -1;
  abs_lcm_bcu_telemetry_t m;
};

constexpr size_t kTelRing = 4096;
constexpr size_t kSeqRing = 4096;

struct PlantProcess {
  abs_plant::Scenario sc;
  std::string alg;
  abs_proc::BusOptions bus;
  abs_can_transport_t* can = nullptr;
  lcm_t* lcm_pub = nullptr;  // state + telemetry
  abs_hil::PlantNodes* nodes = nullptr;
  std::vector<abs_can_frame_t> rx;  // this period's BCU frames as they came off the bus

  // this period's accumulators
  unsigned bits = 0, cmd_frames = 0, frames_rx = 0;
  bool answered = false;
  int expected_frames = 0;
  uint16_t cur_seq = 0;

  // timing (real time)
  std::vector<int64_t> send_ns = std::vector<int64_t>(kSeqRing, 0);
  std::vector<uint8_t> seq_answered = std::vector<uint8_t>(kSeqRing, 0);
  std::vector<double> latency_us;
  std::vector<double> wake_late_us;
  uint32_t bcu_misses = 0;
  bool ready_seen = false;
  uint64_t acks_stale = 0, acks_current = 0, acks_other = 0;

  std::vector<Telemetry> tel = std::vector<Telemetry>(kTelRing);
  bool telemetry_seen = false;

  // free-running: the BCU judged from its frames
  bool free_running = false;
  uint64_t cur_k = 0;
  int64_t rdu_period[16];          // plant period that last sent RDU_SENSOR_A with this counter (-1: none)
  std::vector<double> cmd_age;     // periods, per BCU_CMD at arrival
  uint64_t cmd_unmatched = 0;
  std::vector<double> status_gap_ms;
  int64_t last_status_ns = 0;

  void on_free_frame(const abs_can_frame_t& f) {
    const int64_t now = abs_monotonic_ns();
    if (f.id == ABS_ID_BCU_STATUS) {
      abs_bcu_status_t st;
      uint16_t ctr;
      if (abs_decode_bcu_status(&f, &st, &ctr) != ABS_MSG_OK) return;
      ready_seen = true;
      if (last_status_ns != 0) status_gap_ms.push_back(static_cast<double>(now - last_status_ns) / 1e6);
      last_status_ns = now;
      return;
    }
    if (f.id != ABS_ID_BCU_CMD_A && f.id != ABS_ID_BCU_CMD_B) return;
    abs_bcu_cmd_t c;
    uint16_t ctr;
    if (abs_decode_bcu_cmd(&f, f.id == ABS_ID_BCU_CMD_A ? 0u : 1u, &c, &ctr) != ABS_MSG_OK) return;
    const int64_t p = rdu_period[c.echo & 0xFu];
    if (p < 0 || static_cast<uint64_t>(p) > cur_k || cur_k - static_cast<uint64_t>(p) >= 16u) {
      ++cmd_unmatched;
      return;
    }
    const uint64_t age = cur_k - static_cast<uint64_t>(p);
    cmd_age.push_back(static_cast<double>(age));
    const int64_t sent = send_ns[static_cast<size_t>(p) % kSeqRing];
    if (sent != 0) latency_us.push_back(static_cast<double>(now - sent) / 1000.0);
  }

  void on_frame(const abs_can_frame_t& f) {
    if (free_running) {
      if (f.id == ABS_ID_HIL_ACK) return;  // not expected from a harness-free BCU
      on_free_frame(f);
      ++frames_rx;
      rx.push_back(f);
      return;
    }
    if (f.id == ABS_ID_HIL_ACK) {
      abs_hil_ack_t a;
      uint16_t ctr;
      if (abs_decode_hil_ack(&f, &a, &ctr) != ABS_MSG_OK) return;
      if (a.flags & ABS_HIL_ACK_READY) { ready_seen = true; return; }
      bcu_misses = a.deadline_misses;
      if (a.flags & ABS_HIL_ACK_STALE) ++acks_stale;
      else if (a.seq == cur_seq) ++acks_current;
      else ++acks_other;
      const size_t slot = a.seq % kSeqRing;
      if (!(a.flags & ABS_HIL_ACK_STALE) && !seq_answered[slot] && send_ns[slot] != 0) {
        seq_answered[slot] = 1;
        latency_us.push_back(static_cast<double>(abs_monotonic_ns() - send_ns[slot]) / 1000.0);
      }
      if (a.seq == cur_seq && !(a.flags & ABS_HIL_ACK_STALE) && !answered) {
        answered = true;
        expected_frames = a.frames;
      }
      return;
    }
    // BCU frames: kept for take_rx (after the fault injector); frames_rx counts
    // what the bus delivered, against the ack's frame count
    ++frames_rx;
    rx.push_back(f);
  }

  // The period's BCU frames to the plant's nodes (through the fault injector
  // when there is one), counted on the bus like run_in_process counts them.
  void take_rx(abs_hil::FaultInjector& faults) {
    auto deliver = [&](const abs_can_frame_t& f) {
      bits += abs_hil::frame_bits(f);
      if (f.id == ABS_ID_BCU_CMD_A || f.id == ABS_ID_BCU_CMD_B) ++cmd_frames;
      nodes->receive(f);
    };
    if (faults.any()) {
      for (const abs_can_frame_t& f : faults.to_plant(rx)) deliver(f);
    } else {
      for (const abs_can_frame_t& f : rx) deliver(f);
    }
    rx.clear();
  }

  void drain() {
    abs_can_frame_t f;
    while (abs_can_transport_receive(can, &f) == HAL_CAN_OK) on_frame(f);
  }

  // Receives until this period is answered (and its frames are in) or the
  // absolute deadline passes. Until spin_until it spins on the socket instead
  // of blocking (real time: a blocked, halted vCPU takes tens of us to wake).
  bool wait_answer(int64_t deadline_ns, int64_t spin_until_ns = 0) {
    for (;;) {
      drain();
      if (answered && static_cast<int>(frames_rx) >= expected_frames) return true;
      const int64_t now = abs_monotonic_ns();
      if (abs_proc::g_stop || now >= deadline_ns) return answered && static_cast<int>(frames_rx) >= expected_frames;
      if (now >= spin_until_ns) abs_can_transport_wait(can, deadline_ns);
    }
  }

  void send(const abs_can_frame_t& f) {
    hal_can_status_t st = abs_can_transport_send(can, &f);
    if (st != HAL_CAN_OK) {
      std::fprintf(stderr, "%s: transport send failed (%d)\n", kProg, static_cast<int>(st));
    }
  }
};

PlantProcess* g_pp = nullptr;
std::string g_bcu_channel = "ABS_BCU";

void on_telemetry(const lcm_recv_buf_t*, const char*, const abs_lcm_bcu_telemetry_t* m, void*);

// Direct udpm mode: messages on channels other than the bus, from inside the receive.
void on_direct(const char* channel, const void* payload, size_t len, void*) {
  if (g_bcu_channel != channel) return;
  abs_lcm_bcu_telemetry_t m;
  if (abs_lcm_bcu_telemetry_t_decode(payload, 0, static_cast<int>(len), &m) < 0) return;
  on_telemetry(nullptr, channel, &m, nullptr);
  abs_lcm_bcu_telemetry_t_decode_cleanup(&m);
}

void on_telemetry(const lcm_recv_buf_t*, const char*, const abs_lcm_bcu_telemetry_t* m, void*) {
  if (!g_pp || m->seq < 0) return;
  g_pp->telemetry_seen = true;
  Telemetry& t = g_pp->tel[static_cast<size_t>(m->seq) % kTelRing];
  if (t.valid && t.seq == m->seq) return;  // keep the step that answered the tick first
  t.valid = true;
  t.seq = m->seq;
  t.m = *m;
}

}  // namespace

int main(int argc, char** argv) {
  abs_proc::BusOptions bus;
  std::string scenario, algorithm, json, trace, summary_file, timing_file, telemetry_url;
  std::string state_channel = "ABS_PLANT", bcu_channel = "ABS_BCU";
  int trace_every = 1, substeps = 0, timeout_ms = 500, ready_timeout_ms = 5000, rt_priority = 81;
  long guard_us = -1, spin_us = 0, answer_spin_us = 0;
  int cpu = -1;
  bool progress = false, publish_state = true, free_running = false, pil_params = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "%s: %s needs a value\n", kProg, a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (abs_proc::parse_bus_option(kProg, argc, argv, i, bus)) continue;
    if (a == "--algorithm") algorithm = value();
    else if (a == "--json") json = value();
    else if (a == "--trace") trace = value();
    else if (a == "--trace-every") trace_every = std::atoi(value().c_str());
    else if (a == "--summary") summary_file = value();
    else if (a == "--timing") timing_file = value();
    else if (a == "--substeps") substeps = std::atoi(value().c_str());
    else if (a == "--timeout-ms") timeout_ms = std::atoi(value().c_str());
    else if (a == "--ready-timeout-ms") ready_timeout_ms = std::atoi(value().c_str());
    else if (a == "--telemetry-url") telemetry_url = value();
    else if (a == "--state-channel") state_channel = value();
    else if (a == "--bcu-channel") bcu_channel = value();
    else if (a == "--no-state") publish_state = false;
    else if (a == "--rt-priority") rt_priority = std::atoi(value().c_str());
    else if (a == "--guard-us") guard_us = std::atol(value().c_str());
    else if (a == "--spin-us") spin_us = std::atol(value().c_str());
    else if (a == "--answer-spin-us") answer_spin_us = std::atol(value().c_str());
    else if (a == "--cpu") cpu = std::atoi(value().c_str());
    else if (a == "--progress") progress = true;
    else if (a == "--free-running") free_running = true;
    else if (a == "--pil-params") pil_params = true;
    else if (a == "-h" || a == "--help") { usage(); return 0; }
    else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "%s: unknown option %s\n", kProg, a.c_str()); return usage(); }
    else if (scenario.empty()) scenario = a;
    else return usage();
  }
  if (scenario.empty()) return usage();
  if (!abs_proc::check_bus_options(kProg, bus)) return 2;
  if (trace_every < 1 || substeps < 0 || timeout_ms < 1) { std::fprintf(stderr, "%s: bad numeric option\n", kProg); return 2; }
  if (free_running && bus.lockstep()) {
    std::fprintf(stderr, "%s: --free-running needs --mode realtime (a free-running BCU has no lockstep)\n", kProg);
    return 2;
  }
  abs_proc::install_signals();

  static PlantProcess pp;
  g_pp = &pp;
  pp.bus = bus;
  pp.free_running = free_running;
  for (int64_t& p : pp.rdu_period) p = -1;
  uint32_t status_every = 10;
  abs_bcu_params_t bcu_params{};
  try {
    pp.sc = abs_plant::load_scenario(scenario);
    if (substeps > 0) pp.sc.simulation.substeps = substeps;
    pp.alg = algorithm.empty() ? pp.sc.controller.algorithm : algorithm;
    bcu_params = abs_hil::bcu_params_from_scenario(pp.sc, pp.alg);  // same validation as abs-sim
    status_every = bcu_params.status_every_periods;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProg, e.what());
    return 2;
  }
  const abs_plant::Scenario& sc = pp.sc;
  const double dt = sc.simulation.bcu_period_s;
  const int64_t T = std::llround(dt * 1e9);
  const int n = sc.aircraft.n_wheels;
  const float g2 = float(sc.aircraft.cb * sc.aircraft.l0 / (2.0 * M_PI));
  if (guard_us < 0) guard_us = static_cast<long>(T / 4000);

  std::ofstream tf;
  if (!trace.empty()) {
    tf.open(trace);
    if (!tf) { std::fprintf(stderr, "%s: cannot write %s\n", kProg, trace.c_str()); return 2; }
  }

  if (!bus.lockstep()) {
    char warn[512];
    if (!hal_linux_pin_cpu(cpu, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
    if (!hal_linux_rt_setup(rt_priority, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
  }
  static abs_can_transport_t can;
  abs_proc::open_transport(kProg, bus,
                           {ABS_ID_BCU_CMD_A, ABS_ID_BCU_CMD_B, ABS_ID_BCU_STATUS, ABS_ID_HIL_ACK}, &can);
  pp.can = &can;
  if (!telemetry_url.empty()) {
    char err[512];
    pp.lcm_pub = abs_lcm_open_checked(telemetry_url.c_str(), err, sizeof err);
    if (!pp.lcm_pub) { std::fprintf(stderr, "%s: telemetry: %s\n", kProg, err); return 3; }
  } else {
    pp.lcm_pub = abs_can_transport_lcm(&can);
  }
  const bool direct = !pp.lcm_pub && abs_can_transport_lcm_direct(&can);
  g_bcu_channel = bcu_channel;
  if (direct) abs_can_transport_lcm_set_handler(&can, on_direct, nullptr);
  auto publish_plant_state = [&](const abs_lcm_plant_state_t& m) {
    if (pp.lcm_pub) {
      abs_lcm_plant_state_t_publish(pp.lcm_pub, state_channel.c_str(), &m);
    } else if (direct) {
      static unsigned char buf[1400];
      const int nb = abs_lcm_plant_state_t_encode(buf, 0, static_cast<int>(sizeof buf), &m);
      if (nb > 0) abs_can_transport_lcm_publish(&can, state_channel.c_str(), buf, static_cast<size_t>(nb));
    }
  };
  if (pp.lcm_pub) {
    abs_lcm_bcu_telemetry_t_subscription_t* s =
        abs_lcm_bcu_telemetry_t_subscribe(pp.lcm_pub, bcu_channel.c_str(), on_telemetry, nullptr);
    if (s) abs_lcm_bcu_telemetry_t_subscription_set_queue_capacity(s, 1000);
  }
  const bool separate_lcm = pp.lcm_pub && pp.lcm_pub != abs_can_transport_lcm(&can);
  auto pump_separate = [&]() {
    if (!separate_lcm) return;
    while (lcm_handle_timeout(pp.lcm_pub, 0) > 0) {}
  };

  abs_plant::Plant plant(sc);
  abs_hil::PlantNodes nodes(n);
  pp.nodes = &nodes;
  pp.rx.reserve(64);
  abs_hil::FaultInjector faults(sc.faults, dt, sc.sensors.seed);  // as run_in_process (docs/scenarios.md)
  abs_hil::Scorer scorer(sc, pp.alg, sc.controller.lambda_d, sc.controller.lambda_p);

  if (pil_params) {
    // the parameter set, byte for byte, with the layout fingerprint the target checks
    const auto* bytes = reinterpret_cast<const uint_least8_t*>(&bcu_params);
    const uint16_t size = static_cast<uint16_t>(sizeof bcu_params);
    const uint32_t layout = abs_pil_params_layout();
    const uint16_t sum = abs_pil_fletcher16(bytes, size);
    abs_can_frame_t f{};
    f.id = ABS_ID_PIL_PARAM_BEGIN;
    f.dlc = 8;
    const uint8_t hdr[8] = {uint8_t(size & 0xFF), uint8_t(size >> 8), uint8_t(layout & 0xFF), uint8_t(layout >> 8 & 0xFF),
                            uint8_t(layout >> 16 & 0xFF), uint8_t(layout >> 24), uint8_t(sum & 0xFF), uint8_t(sum >> 8)};
    for (int i = 0; i < 8; ++i) f.data[i] = hdr[i];
    pp.send(f);
    for (uint16_t off = 0; off < size; off = static_cast<uint16_t>(off + ABS_PIL_PARAM_CHUNK)) {
      abs_can_frame_t d{};
      d.id = ABS_ID_PIL_PARAM_DATA;
      d.dlc = 8;
      d.data[0] = static_cast<uint_least8_t>(off & 0xFF);
      d.data[1] = static_cast<uint_least8_t>(off >> 8);
      for (uint16_t j = 0; j < ABS_PIL_PARAM_CHUNK && off + j < size; ++j) d.data[2 + j] = bytes[off + j];
      pp.send(d);
    }
    std::fprintf(stderr, "%s: parameter set sent (%u bytes, layout %08x)\n", kProg, static_cast<unsigned>(size),
                 static_cast<unsigned>(layout));
  }

  // --- wait for the BCU ---
  {
    const int64_t until = abs_monotonic_ns() + static_cast<int64_t>(ready_timeout_ms) * 1000000LL;
    while (!pp.ready_seen && !abs_proc::g_stop && abs_monotonic_ns() < until) {
      abs_can_transport_wait(&can, std::min<int64_t>(until, abs_monotonic_ns() + 50000000LL));
      pp.drain();
    }
    if (abs_proc::g_stop) { std::fprintf(stderr, "%s: interrupted while waiting for the BCU\n", kProg); return 130; }
    if (!pp.ready_seen) {
      std::fprintf(stderr,
                   free_running
                       ? "%s: no BCU_STATUS within %.1f s on %s (channel/interface %s): is the BCU powered and on "
                         "the bus (abs-bcu --no-harness with the same --transport, --channel/--iface, --lcm-url)?\n"
                       : "%s: no BCU answered within %.1f s on %s (channel/interface %s): is abs-bcu running with the "
                         "same --transport, --channel/--iface and --lcm-url?\n",
                   kProg, ready_timeout_ms / 1000.0, bus.transport.c_str(),
                   bus.transport == "lcm" ? bus.channel.c_str() : bus.iface.c_str());
      return 4;
    }
  }
  std::fprintf(stderr, "%s: %s on %s, %s%s over %s, BCU ready\n", kProg, pp.alg.c_str(), sc.name.c_str(),
               bus.mode.c_str(), free_running ? " (free-running)" : "", bus.transport.c_str());

  // --- trace (rows wait for the BCU's telemetry of their period) ---
  if (tf.is_open()) abs_hil::write_trace_header(tf, n);
  std::deque<TraceRow> pending;
  auto write_row = [&](const TraceRow& row) {
    const Telemetry& t = pp.tel[static_cast<size_t>(row.k & 0xFFFFu) % kTelRing];
    const bool have = t.valid && t.seq == static_cast<int32_t>(row.k & 0xFFFFu);
    abs_hil::TraceBcuSignals sig[abs_plant::kMaxWheels];
    if (have) {
      const auto& m = t.m;
      for (int w = 0; w < n; ++w)
        sig[w] = abs_hil::TraceBcuSignals{m.lambda_ref[w], m.x2d_pa[w], m.u_radps[w], m.d1_hat[w], m.d2_hat[w],
                                          m.f1[w], m.g1[w], m.triggered[w] != 0, int(m.mode[w])};
    }
    abs_hil::write_trace_row(tf, row.st, n, row.held, have ? sig : nullptr, g2);
  };
  auto flush_rows = [&](uint64_t k_now, bool all) {
    while (!pending.empty()) {
      const TraceRow& row = pending.front();
      const Telemetry& t = pp.tel[static_cast<size_t>(row.k & 0xFFFFu) % kTelRing];
      const bool have = t.valid && t.seq == static_cast<int32_t>(row.k & 0xFFFFu);
      if (!have && !all && k_now - row.k < 200) break;
      write_row(row);
      pending.pop_front();
    }
  };

  // --- the loop ---
  const uint64_t max_periods = static_cast<uint64_t>(std::ceil(sc.t_max / dt));
  const bool lockstep = bus.lockstep();
  bool stopped = false;
  abs_plant::PlantState prev = plant.state();
  int last_progress = -1;
  uint16_t tick_counter = 0;
  abs_hil::RtTiming rt;
  uint64_t late_run = 0;
  int64_t t0 = abs_monotonic_ns() + 5000000LL;
  std::vector<abs_can_frame_t> out;
  std::string failure;
  uint64_t k = 0;
  pp.latency_us.reserve(max_periods);  // no reallocation inside the loop
  pp.cmd_age.reserve(max_periods);
  pp.status_gap_ms.reserve(max_periods / 4 + 16);
  pp.wake_late_us.reserve(max_periods);
  const int64_t wall_start = abs_monotonic_ns();
  for (; k < max_periods; ++k) {
    const abs_plant::PlantState st = plant.state();
    if (st.V < sc.aircraft.stop_speed) { stopped = true; break; }
    if (faults.any()) {
      faults.begin_period(st.t);
      faults.plant(plant);
      (void)faults.restart_bcu();  // abs-bcu re-initialises its firmware itself (its own injector)
    }
    abs_plant::SensorReadings r = plant.measure();
    if (faults.any()) faults.sensors(r);
    std::vector<abs_can_frame_t> frames = nodes.sensor_frames(r, true);
    if (faults.any()) frames = faults.to_bcu(frames);
    pp.bits = 0; pp.cmd_frames = 0; pp.frames_rx = 0; pp.answered = false; pp.expected_frames = 0;
    pp.rx.clear();  // frames drained outside a period (before the first) are not this period's
    pp.cur_seq = static_cast<uint16_t>(k & 0xFFFFu);
    pp.cur_k = k;
    out.clear();
    for (const abs_can_frame_t& f : frames) {
      pp.bits += abs_hil::frame_bits(f);
      if (f.id != ABS_ID_RDU_SENSOR_A) out.push_back(f);
    }
    for (const abs_can_frame_t& f : frames)
      if (f.id == ABS_ID_RDU_SENSOR_A) {
        out.push_back(f);
        if (free_running) pp.rdu_period[f.data[1] & 0xFu] = static_cast<int64_t>(k);  // its alive counter
      }
    if (!free_running) {
      abs_hil_tick_t tick{pp.cur_seq};
      abs_can_frame_t tf_tick;
      abs_encode_hil_tick(&tick, tick_counter, &tf_tick);
      tick_counter = static_cast<uint16_t>((tick_counter + 1u) & 0xFu);
      out.push_back(tf_tick);
    }

    if (!lockstep) {
      const int64_t due = t0 + static_cast<int64_t>(k) * T;
      const int64_t late = hal_linux_sleep_until_ns(due, spin_us * 1000LL, &abs_proc::g_stop);
      pp.wake_late_us.push_back(static_cast<double>(late) / 1000.0);
      if (late > T / 2) {
        // A stall of the host: the world paused with the plant. Re-base the
        // clock so this period gets its whole answer window, instead of
        // running the missed periods unanswered in a burst; counted, and
        // judged in the timing verdict.
        ++rt.plant_stalls;
        rt.paused_ms += static_cast<double>(late) / 1e6;
        rt.longest_stall_ms = std::max(rt.longest_stall_ms, static_cast<double>(late) / 1e6);
        t0 += late;
      }
    }
    if (abs_proc::g_stop) { failure = "interrupted"; break; }
    const size_t slot = pp.cur_seq % kSeqRing;
    pp.seq_answered[slot] = 0;
    pp.send_ns[slot] = abs_monotonic_ns();
    for (const abs_can_frame_t& f : out) pp.send(f);

    if (lockstep) {
      if (!pp.wait_answer(abs_monotonic_ns() + timeout_ms * 1000000LL)) {
        if (abs_proc::g_stop) { failure = "interrupted"; break; }
        std::fprintf(stderr, "%s: no answer to period %" PRIu64 " within %d ms: re-sending once\n", kProg, k,
                     timeout_ms);
        for (const abs_can_frame_t& f : out) pp.send(f);
        if (!pp.wait_answer(abs_monotonic_ns() + timeout_ms * 1000000LL)) {
          char buf[512];
          if (pp.answered)
            std::snprintf(buf, sizeof buf,
                          "period %" PRIu64 " (t = %.3f s) was answered but %u of %d BCU frames arrived "
                          "after a re-send: frames lost on the bus",
                          k, st.t, pp.frames_rx, pp.expected_frames);
          else
            std::snprintf(buf, sizeof buf,
                          "the BCU did not answer period %" PRIu64 " (t = %.3f s) within 2 x %d ms "
                          "(sent, timed out, re-sent once, timed out): is abs-bcu still running?",
                          k, st.t, timeout_ms);
          failure = abs_proc::g_stop ? "interrupted" : buf;
          break;
        }
      }
    } else if (free_running) {
      // no answer to wait for: take what arrives until the guard
      const int64_t guard_end = t0 + static_cast<int64_t>(k + 1) * T - guard_us * 1000LL;
      (void)pp.wait_answer(guard_end, pp.send_ns[slot] + answer_spin_us * 1000LL);
      if (abs_proc::g_stop) { failure = "interrupted"; break; }
    } else {
      const int64_t guard_end = t0 + static_cast<int64_t>(k + 1) * T - guard_us * 1000LL;
      if (!pp.wait_answer(guard_end, pp.send_ns[slot] + answer_spin_us * 1000LL)) {
        ++rt.late_answers;
        rt.longest_late_run = std::max(rt.longest_late_run, ++late_run);
      } else {
        late_run = 0;
      }
      if (abs_proc::g_stop) { failure = "interrupted"; break; }
    }
    pump_separate();
    pp.take_rx(faults);

    double held[4] = {0, 0, 0, 0};
    for (int w = 0; w < n; ++w) {
      held[w] = nodes.held_command(w);
      plant.set_motor_command(w, held[w]);
    }
    scorer.sample(st, held, nodes.status_seen() ? nodes.status().wheel_modes : 0u, pp.bits, pp.cmd_frames,
                  nodes.status_seen() ? nodes.status().status_word : 0u);

    if (tf.is_open() && (k % static_cast<uint64_t>(trace_every) == 0)) {
      TraceRow row{k, st, {held[0], held[1], held[2], held[3]}};
      pending.push_back(row);
    }
    if (tf.is_open()) flush_rows(k, false);
    if (publish_state && (pp.lcm_pub || direct)) {
      abs_lcm_plant_state_t m;
      std::memset(&m, 0, sizeof m);
      m.utime = pp.send_ns[slot] / 1000;
      m.period = static_cast<int32_t>(k);
      m.t = st.t; m.V = st.V; m.s = st.s; m.ax = st.ax;
      m.segment = static_cast<int8_t>(st.segment);
      m.n_wheels = static_cast<int8_t>(n);
      const uint16_t modes = nodes.status_seen() ? nodes.status().wheel_modes : 0u;
      for (int w = 0; w < n; ++w) {
        const auto& ws = st.wheel[w];
        m.w[w] = ws.w; m.slip[w] = ws.slip; m.mu[w] = ws.mu; m.P[w] = ws.P;
        m.w_cmd[w] = held[w]; m.w_act[w] = ws.w_act; m.N_m[w] = ws.N_m;
        m.bcu_modes[w] = static_cast<int8_t>((modes >> (2 * w)) & 3u);
      }
      publish_plant_state(m);
    }
    if (progress) abs_hil::show_progress(last_progress, st, sc.v0);
    prev = st;
    plant.step(dt);
  }
  const double wall_s = static_cast<double>(abs_monotonic_ns() - wall_start) / 1e9;
  if (progress) abs_hil::end_progress();
  if (!failure.empty()) {
    std::fprintf(stderr, "%s: run failed: %s\n", kProg, failure.c_str());
    abs_can_transport_close(&can);
    return failure == "interrupted" ? 130 : 5;
  }
  abs_plant::PlantState end = plant.state();
  if (stopped && prev.V > end.V) {
    double f = (prev.V - sc.aircraft.stop_speed) / (prev.V - end.V);
    end.s = prev.s + f * (end.s - prev.s);
    end.t = prev.t + f * (end.t - prev.t);
  }
  abs_hil::RunRecord rec = scorer.finish(end, stopped);
  rec.transport = bus.transport;
  rec.mode = bus.mode;
  if (!lockstep) {
    rt.periods = rec.periods;
    rt.period_us = static_cast<double>(T) / 1000.0;
    rt.bcu_timer_steps = pp.bcu_misses;
    rt.latency_samples = pp.latency_us.size();
    rt.latency_p50_us = abs_hil::percentile(pp.latency_us, 0.50);
    rt.latency_p99_us = abs_hil::percentile(pp.latency_us, 0.99);
    rt.latency_max_us = pp.latency_us.empty() ? -1.0 : *std::max_element(pp.latency_us.begin(), pp.latency_us.end());
    rt.wake_late_p50_us = abs_hil::percentile(pp.wake_late_us, 0.50);
    rt.wake_late_p99_us = abs_hil::percentile(pp.wake_late_us, 0.99);
    rt.wake_late_max_us =
        pp.wake_late_us.empty() ? -1.0 : *std::max_element(pp.wake_late_us.begin(), pp.wake_late_us.end());
    rt.wall_s = wall_s;
    if (free_running) {
      rt.free_running = true;
      rt.bcu_timer_steps = 0;  // no HIL_ACK: the BCU's own count is not known
      rt.cmd_samples = pp.cmd_age.size();
      rt.cmd_unmatched = pp.cmd_unmatched;
      rt.cmd_age_p50 = abs_hil::percentile(pp.cmd_age, 0.50);
      rt.cmd_age_p99 = abs_hil::percentile(pp.cmd_age, 0.99);
      rt.cmd_age_max = pp.cmd_age.empty() ? -1.0 : *std::max_element(pp.cmd_age.begin(), pp.cmd_age.end());
      rt.stale_commands = static_cast<uint64_t>(std::count_if(pp.cmd_age.begin(), pp.cmd_age.end(),
                                                              [](double a) { return a >= 2.0; }));
      rt.status_frames = pp.status_gap_ms.size() + (pp.last_status_ns != 0 ? 1u : 0u);
      rt.status_interval_p50_ms = abs_hil::percentile(pp.status_gap_ms, 0.50);
      rt.status_interval_p99_ms = abs_hil::percentile(pp.status_gap_ms, 0.99);
      rt.status_interval_max_ms =
          pp.status_gap_ms.empty() ? -1.0 : *std::max_element(pp.status_gap_ms.begin(), pp.status_gap_ms.end());
      double sum = 0.0;
      uint64_t silences = 0;
      const double nominal_ms = static_cast<double>(status_every) * dt * 1e3;
      for (double g : pp.status_gap_ms) {
        sum += g;
        if (g > 3.0 * nominal_ms) ++silences;
      }
      rt.bcu_silences = silences;
      rt.bcu_period_est_us = pp.status_gap_ms.empty()
                                 ? -1.0
                                 : sum / static_cast<double>(pp.status_gap_ms.size()) / status_every * 1e3;
    }
    abs_hil::judge(rt);
    rec.deadline_misses = static_cast<int64_t>(rt.deadline_misses);
    rec.latency_p50_us = rt.latency_p50_us;
    rec.latency_p99_us = rt.latency_p99_us;
    rec.latency_max_us = rt.latency_max_us;
    rec.has_timing = true;
    rec.timing = rt;
  }

  // remaining telemetry for the trace
  if (tf.is_open()) {
    const int64_t until = abs_monotonic_ns() + 300000000LL;
    while (!pending.empty() && pp.telemetry_seen && abs_monotonic_ns() < until) {
      abs_can_transport_wait(&can, abs_monotonic_ns() + 20000000LL);
      pp.drain();
      pump_separate();
      flush_rows(k, false);
      const TraceRow& row = pending.front();
      const Telemetry& t = pp.tel[static_cast<size_t>(row.k & 0xFFFFu) % kTelRing];
      if (!(t.valid && t.seq == static_cast<int32_t>(row.k & 0xFFFFu)) && abs_monotonic_ns() > until - 200000000LL)
        break;  // 100 ms without this row's telemetry: give up, leave its BCU columns empty
    }
    flush_rows(k, true);
    tf.close();
  }

  const std::string text = abs_hil::summary(rec);
  auto write_file = [&](const std::string& path, const std::string& body) {
    if (path.empty()) return true;
    std::ofstream o(path);
    if (!o) { std::fprintf(stderr, "%s: cannot write %s\n", kProg, path.c_str()); return false; }
    o << body;
    return true;
  };
  bool ok = write_file(json, abs_hil::to_json(rec)) && write_file(summary_file, text);
  {
    char buf[2048];
    const double sim_s = static_cast<double>(rec.periods) * dt;
    std::snprintf(buf, sizeof buf,
                  "{\n  \"mode\": \"%s\",\n  \"transport\": \"%s\",\n  \"period_us\": %.1f,\n  \"periods\": %" PRIu64
                  ",\n  \"simulated_s\": %.4f,\n  \"wall_s\": %.4f,\n  \"speed_x_realtime\": %.3f",
                  bus.mode.c_str(), bus.transport.c_str(), T / 1000.0, rec.periods, sim_s, wall_s,
                  wall_s > 0 ? sim_s / wall_s : 0.0);
    std::string body = buf;
    if (!lockstep) {
      std::snprintf(buf, sizeof buf,
                    ",\n  \"guard_us\": %ld,\n  \"acks_in_period\": %llu,\n  \"acks_after_guard\": %llu,"
                    "\n  \"acks_stale\": %llu,\n  \"timing\": ",
                    guard_us, (unsigned long long)pp.acks_current, (unsigned long long)pp.acks_other,
                    (unsigned long long)pp.acks_stale);
      body += buf + abs_hil::timing_json(rt, "  ");
    }
    body += "\n}\n";
    ok = write_file(timing_file, body) && ok;
    if (!lockstep)
      std::fprintf(stderr, "%s: %s", kProg, abs_hil::verdict_line(rt).c_str() + 2);
    else
      std::fprintf(stderr, "%s: %.2f s simulated in %.2f s wall (%.1f x real time)\n", kProg, sim_s, wall_s,
                   wall_s > 0 ? sim_s / wall_s : 0.0);
  }
  if (separate_lcm) lcm_destroy(pp.lcm_pub);
  abs_can_transport_close(&can);
  if (!ok) return 2;
  return rec.stopped ? 0 : 1;
}
