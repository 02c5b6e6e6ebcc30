// abs-bcu: the BCU firmware in a Linux process (firmware + hal/linux shim).
//
//   real time  abs_bcu_step every period on absolute CLOCK_MONOTONIC deadlines,
//              mlockall + SCHED_FIFO when permitted (--cpu pins it). The grid
//              is locked to the plant's HIL_TICK arrivals (run_realtime); each
//              period the BCU waits up to --rx-window-us for that period's
//              sensor frames, then steps with whatever it has.
//   lockstep   one step per HIL_TICK (the plant sends it after the period's
//              sensor frames); a repeated tick re-sends the cached answer.
// After every step it sends HIL_ACK carrying the tick's 16-bit sequence number,
// so the plant knows the period was answered even when the ETM sent nothing,
// and publishes its internal signals as abs_lcm.bcu_telemetry_t on ABS_BCU.
// A scenario's bcu_restart fault: abs-bcu keeps its own abs_hil::FaultInjector
// (same scenario, same seed as abs-plant's) and asks it, right after the step
// of period s, whether period s + 1 (t = (s + 1) T) restarts the BCU; if so it
// re-initialises the firmware before any of that period's frames are fed to
// it, which is where run_in_process restarts it. All other faults are the
// plant's (abs-plant applies them to what it sends and receives).
#include <cerrno>
#include <cinttypes>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <lcm/lcm.h>

#include "abs_hil/closed_loop.hpp"
#include "process_common.hpp"

extern "C" {
#include "abs/bcu.h"
#include "abs_lcm_bcu_telemetry_t.h"
#include "hal_linux/hal_linux.h"
}

namespace {

const char* kProg = "abs-bcu";

int usage() {
  std::fprintf(stderr,
               "usage: abs-bcu SCENARIO.toml [--algorithm NAME] [--transport lcm|socketcan] [--iface vcan0]\n"
               "               [--lcm-url URL] [--channel ABS_CAN] [--mode lockstep|realtime]\n"
               "               [--telemetry-url URL | --no-telemetry] [--telemetry-channel ABS_BCU]\n"
               "               [--rt-priority N] [--rx-window-us N] [--lead-us N] [--spin-us N] [--cpu N]\n"
               "  real time: the period grid follows the plant's HIL_TICK arrivals; each period starts\n"
               "  lead-us (100) before its tick is due, spins on the socket for spin-us (150; 0: never spins)\n"
               "  and waits up to rx-window-us (0.8 period) past its start for the tick; --cpu N pins it\n"
               "  to CPU N (default -1: not pinned)\n");
  return 2;
}

struct Bcu {
  abs_bcu_t bcu;
  float dt = 0.001f;
  uint32_t period_us = 1000;
  abs_can_transport_t* can = nullptr;
  lcm_t* telemetry = nullptr;
  bool telemetry_direct = false;  // LCM transport in direct udpm mode: publish through it
  std::string telemetry_channel = "ABS_BCU";
  uint16_t ack_counter = 0;
  uint32_t deadline_misses = 0;
  int32_t last_seq = -1;
  abs_can_frame_t cache[9];
  uint16_t cache_n = 0;
  uint32_t frames_rejected = 0;
  uint32_t ticks_gap = 0;
  uint32_t send_errors = 0;
  // bcu_restart faults (only begin_period/restart_bcu are used here)
  abs_hil::FaultInjector* faults = nullptr;
  abs_bcu_params_t params{};
  uint32_t restarts = 0;
  int64_t prepared = -1;  // the last period prepare() was called for
  double dt_s = 0.001;    // the scenario's period, double (dt is the firmware's float)

  // Before period s's frames reach the firmware: the restart fault of period s.
  // s is the plant's period number (unwrapped); the fault's time is s T.
  void prepare(int64_t s) {
    if (!faults || s <= prepared) return;
    for (int64_t p = prepared + 1; p <= s; ++p) {
      faults->begin_period(static_cast<double>(p) * static_cast<double>(dt_s));
      if (faults->restart_bcu()) {
        abs_bcu_init(&bcu, &params);
        ++restarts;
        std::fprintf(stderr, "abs-bcu: bcu_restart fault: firmware re-initialised before period %" PRId64 "\n", p);
      }
    }
    prepared = s;
  }

  void send(const abs_can_frame_t& f) {
    if (hal_can_send(&f) != HAL_CAN_OK) ++send_errors;
  }

  void send_ack(uint16_t seq, uint16_t flags, uint16_t frames) {
    abs_hil_ack_t a{seq, flags, frames, static_cast<uint16_t>(deadline_misses > 0xFFFFu ? 0xFFFFu : deadline_misses)};
    abs_can_frame_t f;
    abs_encode_hil_ack(&a, ack_counter, &f);
    ack_counter = static_cast<uint16_t>((ack_counter + 1u) & 0xFu);
    send(f);
    cache[cache_n] = f;
  }

  // Frames other than the tick go to the firmware; returns true for a tick.
  bool handle(const abs_can_frame_t& f, uint16_t* seq) {
    if (f.id == ABS_ID_HIL_TICK) {
      abs_hil_tick_t t;
      uint16_t ctr;
      if (abs_decode_hil_tick(&f, &t, &ctr) != ABS_MSG_OK) return false;
      *seq = t.seq;
      return true;
    }
    if (abs_bcu_rx_frame(&bcu, &f) != ABS_MSG_OK) ++frames_rejected;
    return false;
  }

  void step(uint16_t seq, uint16_t flags) {
    abs_bcu_report_bus_errors(&bcu, hal_can_take_error_events());
    abs_can_frame_t out[8];
    uint16_t n = abs_bcu_step(&bcu, dt, out, 8);
    for (uint16_t i = 0; i < n; ++i) {
      send(out[i]);
      cache[i] = out[i];
    }
    cache_n = n;
    send_ack(seq, flags, n);
    last_seq = seq;
    const bool fault = !bcu.config_ok || (bcu.status_word & ABS_STATUS_DEGRADED) != 0u ||
                       (bcu.fault_word & (ABS_FAULT_RDU_TIMEOUT | ABS_FAULT_FB_TIMEOUT | ABS_FAULT_CONFIG |
                                          ABS_FAULT_EMAC | ABS_FAULT_NONFINITE)) != 0u;
    hal_fault_set(HAL_FAULT_BCU, fault);
    hal_linux_time_tick();
    hal_watchdog_service_period();
    publish_telemetry();
  }

  void resend_cached() {
    for (uint16_t i = 0; i <= cache_n; ++i) send(cache[i]);
  }

  void publish_telemetry() {
    if (!telemetry && !telemetry_direct) return;
    abs_lcm_bcu_telemetry_t m;
    std::memset(&m, 0, sizeof m);
    m.utime = abs_monotonic_ns() / 1000;
    m.period = static_cast<int32_t>(hal_time_periods());
    m.seq = last_seq;
    m.status_word = static_cast<int16_t>(bcu.status_word);
    m.fault_word = static_cast<int16_t>(bcu.fault_word);
    m.fault_output = hal_fault_get(HAL_FAULT_BCU) ? 1 : 0;
    m.deadline_misses = static_cast<int32_t>(deadline_misses);
    m.watchdog_misses = static_cast<int32_t>(hal_linux_watchdog_misses());
    m.frames_ok = static_cast<int32_t>(bcu.cnt.frames_ok);
    m.frames_rejected = static_cast<int32_t>(frames_rejected);
    m.n_wheels = static_cast<int8_t>(bcu.p.n_wheels);
    for (int w = 0; w < static_cast<int>(bcu.p.n_wheels) && w < 4; ++w) {
      const abs_bcu_channel_signals_t& s = bcu.ch[w].sig;
      m.mode[w] = static_cast<int8_t>(s.mode);
      m.lambda[w] = s.lambda;
      m.lambda_ref[w] = s.lambda_ref;
      m.e1[w] = s.e1;
      m.e2_pa[w] = s.e2_pa;
      m.x2d_pa[w] = s.x2d_pa;
      m.f1[w] = s.f1;
      m.g1[w] = s.g1;
      m.u_radps[w] = s.u_radps;
      m.u_sent_radps[w] = s.u_sent_radps;
      m.d1_hat[w] = s.d1_hat;
      m.d2_hat[w] = s.d2_hat;
      m.triggered[w] = s.triggered ? 1 : 0;
    }
    if (telemetry) {
      abs_lcm_bcu_telemetry_t_publish(telemetry, telemetry_channel.c_str(), &m);
    } else {
      static unsigned char buf[1400];
      const int n = abs_lcm_bcu_telemetry_t_encode(buf, 0, static_cast<int>(sizeof buf), &m);
      if (n > 0) abs_can_transport_lcm_publish(can, telemetry_channel.c_str(), buf, static_cast<size_t>(n));
    }
  }
};

// Before the first tick: announce readiness every 20 ms. Returns the first
// tick's sequence number, or -1 when stopped.
int32_t wait_first_tick(Bcu& b) {
  int64_t next_ready = 0;
  while (!abs_proc::g_stop) {
    int64_t now = abs_monotonic_ns();
    if (now >= next_ready) {
      b.send_ack(0xFFFFu, ABS_HIL_ACK_READY, 0);
      next_ready = now + 20000000LL;
    }
    abs_can_transport_wait(b.can, next_ready);
    abs_can_frame_t f;
    while (abs_can_transport_receive(b.can, &f) == HAL_CAN_OK) {
      uint16_t seq;
      if (b.handle(f, &seq)) return seq;
    }
  }
  return -1;
}

void run_lockstep(Bcu& b) {
  b.prepare(0);
  int32_t first = wait_first_tick(b);
  if (first < 0) return;
  int64_t s_last = first;  // unwrapped
  b.step(static_cast<uint16_t>(first), 0);
  b.prepare(s_last + 1);
  while (!abs_proc::g_stop) {
    abs_can_transport_wait(b.can, abs_monotonic_ns() + 200000000LL);
    abs_can_frame_t f;
    while (!abs_proc::g_stop && abs_can_transport_receive(b.can, &f) == HAL_CAN_OK) {
      uint16_t seq;
      if (!b.handle(f, &seq)) continue;
      if (seq == static_cast<uint16_t>(b.last_seq)) {  // the plant timed out and re-sent: answer again
        b.resend_cached();
        continue;
      }
      if (seq != static_cast<uint16_t>(b.last_seq + 1)) ++b.ticks_gap;
      s_last += static_cast<int16_t>(static_cast<uint16_t>(seq - static_cast<uint16_t>(s_last)));
      b.step(seq, 0);
      b.prepare(s_last + 1);
    }
  }
}

// Receives everything queued; remembers the newest tick at or after s_next
// (unwrapped against s_last). Returns true when such a tick is in.
bool take_ticks(Bcu& b, int64_t s_last, int64_t s_next, int64_t* s_got, int64_t* arrival) {
  abs_can_frame_t f;
  bool got = false;
  while (abs_can_transport_receive(b.can, &f) == HAL_CAN_OK) {
    uint16_t s16;
    if (!b.handle(f, &s16)) continue;
    const int64_t s = s_last + static_cast<int16_t>(static_cast<uint16_t>(s16 - static_cast<uint16_t>(s_last)));
    if (s < s_next) continue;  // an old tick that arrived late: its frames are in, its period is gone
    if (!got || s > *s_got) {
      *s_got = s;
      *arrival = b.can->last_rx_ns;
    }
    got = true;
  }
  return got;
}

void run_realtime(Bcu& b, int64_t rx_window_ns, int64_t lead_ns, int64_t spin_ns) {
  b.prepare(0);
  int32_t first = wait_first_tick(b);
  if (first < 0) return;
  const int64_t T = static_cast<int64_t>(b.period_us) * 1000LL;
  // The BCU's grid is locked to the plant's ticks: tick s (the plant's period
  // number, unwrapped from 16 bits) is expected at phase + s T, and BCU period
  // s starts lead_ns before that. The phase follows the arrivals all the time
  // (a PLL with an asymmetric gain): an earlier arrival moves it at once (the
  // transport only ever adds delay), a later one pulls it by 1/64 of the error,
  // and arrivals more than T/4 late (a stall) are ignored. Because the period
  // index is the tick's own number, a stall cannot leave the BCU a period
  // behind: afterwards it waits for the next tick the plant will send.
  int64_t s_last = first;
  int64_t phase = b.can->last_rx_ns - s_last * T;
  hal_linux_time_anchor(phase - lead_ns);
  b.step(static_cast<uint16_t>(first), 0);
  b.prepare(s_last + 1);
  int64_t s_next = s_last + 1;
  int64_t prev_trigger = abs_monotonic_ns();
  while (!abs_proc::g_stop) {
    const int64_t start = phase + s_next * T - lead_ns;  // this period's deadline
    const int64_t spin_end = start + spin_ns;
    const int64_t window_end = start + rx_window_ns;
    int64_t s_got = -1, arrival = 0;
    bool fresh = false;
    // The BCU's own misses: waking more than T/2 past its period start, or
    // (when a late tick made the previous step end after this start) having
    // taken more than T/2 from that step's trigger to here. A late tick is the
    // plant's miss and is counted there, not here.
    const int64_t entered = abs_monotonic_ns();
    bool started = entered >= start;
    if (started && entered - prev_trigger > T / 2) {
      const int64_t late = entered - prev_trigger;
      b.deadline_misses += late > T ? static_cast<uint32_t>(late / T) : 1u;
    }
    // until the deadline: blocked on the socket (a frame wakes it), then spin
    // up to spin_ns on the socket, then block again until the window closes
    for (;;) {
      const int64_t now = abs_monotonic_ns();
      if (!started && now >= start) {
        // the BCU's own lateness (its wake-up past its deadline), as before the
        // grid followed the ticks: a late tick is the plant's miss, not this one
        started = true;
        const int64_t late = now - start;
        if (late > T) b.deadline_misses += static_cast<uint32_t>(late / T);
        else if (late > T / 2) ++b.deadline_misses;
      }
      fresh = take_ticks(b, s_last, s_next, &s_got, &arrival);
      if (fresh || abs_proc::g_stop || now >= window_end) break;
      if (now < start || now >= spin_end) abs_can_transport_wait(b.can, now < start ? start : window_end);
    }
    if (abs_proc::g_stop) break;
    prev_trigger = fresh ? arrival : abs_monotonic_ns();
    if (fresh) {
      const int64_t err = arrival - (phase + s_got * T);
      if (err < 0) phase += err;
      else if (err < T / 4) phase += err / 64;
      hal_linux_time_anchor(phase - lead_ns);
      b.step(static_cast<uint16_t>(s_got), 0);
      s_last = s_got;
    } else {
      // no tick by the end of the window: step on the timer with what it has
      // (a DSP would); the ack says Stale and carries the last tick answered
      b.step(static_cast<uint16_t>(b.last_seq), ABS_HIL_ACK_STALE);
      s_last = s_next;
    }
    b.prepare(s_last + 1);
    s_next = s_last + 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  abs_proc::BusOptions bus;
  std::string scenario, algorithm, telemetry_url, telemetry_channel = "ABS_BCU";
  bool telemetry_off = false;
  int rt_priority = 80;
  long rx_window_us = -1;
  long lead_us = 100;
  long spin_us = 150;
  int cpu = -1;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "%s: %s needs a value\n", kProg, a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (abs_proc::parse_bus_option(kProg, argc, argv, i, bus)) continue;
    if (a == "--algorithm") algorithm = value();
    else if (a == "--telemetry-url") telemetry_url = value();
    else if (a == "--telemetry-channel") telemetry_channel = value();
    else if (a == "--no-telemetry") telemetry_off = true;
    else if (a == "--rt-priority") rt_priority = std::atoi(value().c_str());
    else if (a == "--rx-window-us") rx_window_us = std::atol(value().c_str());
    else if (a == "--lead-us") lead_us = std::atol(value().c_str());
    else if (a == "--spin-us") spin_us = std::atol(value().c_str());
    else if (a == "--cpu") cpu = std::atoi(value().c_str());
    else if (a == "-h" || a == "--help") { usage(); return 0; }
    else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "%s: unknown option %s\n", kProg, a.c_str()); return usage(); }
    else if (scenario.empty()) scenario = a;
    else return usage();
  }
  if (scenario.empty()) return usage();
  if (!abs_proc::check_bus_options(kProg, bus)) return 2;
  abs_proc::install_signals();

  static Bcu b;  // static: the BCU state stays in locked, pre-faulted memory
  abs_bcu_params_t params;
  try {
    abs_plant::Scenario sc = abs_plant::load_scenario(scenario);
    const std::string alg = algorithm.empty() ? sc.controller.algorithm : algorithm;
    params = abs_hil::bcu_params_from_scenario(sc, alg);
    static abs_hil::FaultInjector faults(sc.faults, sc.simulation.bcu_period_s, sc.sensors.seed);
    if (faults.any()) b.faults = &faults;
    b.params = params;
    b.dt_s = sc.simulation.bcu_period_s;
    b.dt = static_cast<float>(sc.simulation.bcu_period_s);
    b.period_us = static_cast<uint32_t>(std::lround(sc.simulation.bcu_period_s * 1e6));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProg, e.what());
    return 2;
  }
  if (rx_window_us < 0) rx_window_us = static_cast<long>(b.period_us) * 8 / 10;

  if (!bus.lockstep()) {
    char warn[512];
    if (!hal_linux_pin_cpu(cpu, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
    if (!hal_linux_rt_setup(rt_priority, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
  }
  static abs_can_transport_t can;
  abs_proc::open_transport(kProg, bus,
                           {ABS_ID_RDU_SENSOR_A, ABS_ID_RDU_SENSOR_B, ABS_ID_EMAC_FB_BASE, ABS_ID_EMAC_FB_BASE + 1,
                            ABS_ID_EMAC_FB_BASE + 2, ABS_ID_EMAC_FB_BASE + 3, ABS_ID_PILOT_DEMAND, ABS_ID_HIL_TICK},
                           &can);
  b.can = &can;
  if (!telemetry_off) {
    if (!telemetry_url.empty()) {
      char err[512];
      b.telemetry = abs_lcm_open_checked(telemetry_url.c_str(), err, sizeof err);
      if (!b.telemetry) { std::fprintf(stderr, "%s: telemetry: %s\n", kProg, err); return 3; }
    } else {
      b.telemetry = abs_can_transport_lcm(&can);  // LCM transport: same instance; SocketCAN: none
      b.telemetry_direct = abs_can_transport_lcm_direct(&can);
    }
  }
  b.telemetry_channel = telemetry_channel;
  hal_linux_fault_set_log_name(kProg);
  hal_linux_can_attach(&can);
  hal_fault_init();
  if (hal_can_init(1000000u) != HAL_CAN_OK || !hal_time_start(b.period_us)) {
    std::fprintf(stderr, "%s: HAL init failed\n", kProg);
    return 3;
  }
  if (!bus.lockstep()) hal_watchdog_start();  // in lockstep the plant sets the pace: nothing to supervise
  if (!abs_bcu_init(&b.bcu, &params)) {
    std::fprintf(stderr, "%s: the firmware refused the parameters (ABS_FAULT_CONFIG): commanding release\n", kProg);
  }
  std::fprintf(stderr, "%s: %s, %s over %s%s%s, period %u us, telemetry %s\n", kProg,
               abs_algorithm_name(params.algorithm), bus.mode.c_str(), bus.transport.c_str(),
               bus.transport == "socketcan" ? " " : "", bus.transport == "socketcan" ? bus.iface.c_str() : "",
               b.period_us, (b.telemetry || b.telemetry_direct) ? b.telemetry_channel.c_str() : "off");

  if (bus.lockstep()) run_lockstep(b);
  else run_realtime(b, rx_window_us * 1000LL, lead_us * 1000LL, spin_us * 1000LL);

  std::fprintf(stderr,
               "%s: stopped after %" PRIu32 " steps: %" PRIu32 " frames accepted, %" PRIu32 " refused, "
               "%" PRIu32 " command frames, %" PRIu32 " deadline misses, %" PRIu32 " watchdog misses, "
               "%" PRIu32 " tick gaps, %" PRIu32 " send errors, %" PRIu32 " restarts (bcu_restart faults)\n",
               kProg, hal_time_periods(), b.bcu.cnt.frames_ok, b.frames_rejected, b.bcu.cnt.cmd_frames_sent,
               b.deadline_misses, hal_linux_watchdog_misses(), b.ticks_gap, b.send_errors, b.restarts);
  if (b.telemetry && b.telemetry != abs_can_transport_lcm(&can)) lcm_destroy(b.telemetry);
  abs_can_transport_close(&can);
  return 0;
}
