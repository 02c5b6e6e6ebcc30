// abs-bcu: the BCU firmware in a Linux process (firmware + hal/linux shim).
//
// Both modes run one loop (run_loop): every HIL_TICK from the plant (its sync
// frame, sent after the period's sensor frames) is one BCU period.
//   lockstep   the plant waits for each answer; a repeated tick re-sends the
//              cached answer.
//   real time  the plant keeps its 1 kHz clock and does not wait; mlockall +
//              SCHED_FIFO when permitted (--cpu pins it). When no tick arrives
//              for --tick-timeout-ms (20), the BCU steps on its own 1 ms timer
//              with whatever it has, as a DSP task would, until ticks return.
//              A plant that is merely late (a stall of the host) therefore
//              pauses the BCU with it instead of starving its sensor timeouts:
//              the stall is the platform's, reported in the run's timing
//              verdict, not an event of the aircraft.
// After every step it sends HIL_ACK carrying the tick's 16-bit sequence number,
// so the plant knows the period was answered even when the ETM sent nothing,
// and publishes its internal signals as abs_lcm.bcu_telemetry_t on ABS_BCU.
// It is configured from a BCU parameter file alone (docs/bcu-params.md; abs-hil
// has abs-plant --write-bcu-params write a scenario's). Its [test_hooks]
// restart_at_s are a scenario's bcu_restart faults: abs-bcu keeps its own
// abs_hil::BcuRestartSchedule of them (the schedule abs-plant's FaultInjector
// keeps, of the same faults) and asks it, right after the step
// of period s, whether period s + 1 (t = (s + 1) T) restarts the BCU; if so it
// re-initialises the firmware before any of that period's frames are fed to
// it, which is where run_in_process restarts it. All other faults are the
// plant's (abs-plant applies them to what it sends and receives).
// --self-timing FILE: the BCU's own figures (abs_hil/bcu_own_timing.hpp: its
// CPU time per period, its answer time, the periods it left unanswered),
// written when it stops; abs-hil judges them on every real-time run. The test
// hooks --test-burn-us N (N us of thread CPU time burnt before each step) and
// --test-drop-every N (the answer of every Nth period never reaches the
// transport) make a BCU that must fail them (tests/hil, docs/hil.md).
#include <time.h>

#include <cerrno>
#include <cinttypes>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <cstring>
#include <string>
#include <vector>

#include <lcm/lcm.h>

#include "abs_hil/bcu_own_timing.hpp"
#include "abs_hil/bcu_config.hpp"
#include "abs_hil/bcu_restarts.hpp"
#include "process_common.hpp"

extern "C" {
#include "abs/bcu.h"
#include "abs_lcm_bcu_telemetry_t.h"
#include "app/bcu_task.h"
#include "hal_linux/hal_linux.h"
#include "hal_linux/lcm_transport.h"
}

namespace {

const char* kProg = "abs-bcu";

// The calling thread's CPU time: what the BCU spent, however late the host ran it.
int64_t thread_cpu_ns() {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

int usage() {
  std::fprintf(stderr,
               "usage: abs-bcu BCU_PARAMS.toml [--algorithm NAME] [--transport lcm|socketcan] [--iface vcan0]\n"
               "               [--lcm-url URL] [--channel ABS_CAN] [--mode lockstep|realtime]\n"
               "               [--telemetry-url URL | --no-telemetry] [--telemetry-channel ABS_BCU]\n"
               "               [--rt-priority N] [--tick-timeout-ms N] [--cpu N] [--no-harness]\n"
               "  one period per HIL_TICK; real time: without a tick for tick-timeout-ms (20) it steps on its\n"
               "  own timer until ticks return; --cpu N pins it to CPU N (default -1: not pinned)\n"
               "               [--self-timing FILE] [--test-burn-us N] [--test-drop-every N]\n"
               "  --no-harness (real time): as a DSP would, no HIL_ACK, HIL_TICK ignored, one step per period of its\n"
               "  own 1 ms timer (for abs-plant --free-running)\n"
               "  --self-timing FILE: the BCU's own cost and answer time per period, written when it stops\n"
               "  --test-burn-us N, --test-drop-every N: test hooks, a BCU that burns N us of CPU per period or\n"
               "  leaves every Nth period unanswered (docs/hil.md \"The BCU's own figures\")\n");
  return 2;
}

// The BCU task of every target (hal/app/bcu_task.c) does the period's work:
// frames from hal_can_receive into the firmware, the step, the transmission,
// the fault output and the watchdog. What is this process's own is the
// harness glue: HIL_TICK (the period boundary) is the task's end_id, so the
// drain stops at it and hands it back, and after each step the process sends
// HIL_ACK, keeps the answer for a re-sent tick, counts the period
// (hal_linux_time_tick) and publishes telemetry.
struct Bcu {
  abs_bcu_t bcu;
  abs_bcu_task_t task;
  abs_can_frame_t tx[8];
  uint16_t tick_seq = 0;  // of the HIL_TICK that ended the last drain_to_tick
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
  uint32_t ticks_gap = 0;
  uint32_t send_errors = 0;
  // bcu_restart faults (only begin_period/restart_bcu are used here)
  abs_hil::BcuRestartSchedule* faults = nullptr;
  abs_bcu_params_t params{};
  uint32_t restarts = 0;
  uint32_t overruns = 0;  // steps whose own CPU time exceeded the period
  int64_t prepared = -1;  // the last period prepare() was called for
  double dt_s = 0.001;    // the parameter file's period, double (dt is the firmware's float)
  bool harness = true;    // false (--no-harness): no HIL_ACK, ticks ignored
  // the BCU's own figures (--self-timing) and the test hooks
  abs_hil::BcuOwnSamples* own = nullptr;
  int64_t work_start_ns = 0;  // when this period's work began (wake-up, or the previous period's end)
  int64_t cpu_mark_ns = 0;    // thread CPU time at the end of the previous period
  int64_t burn_ns = 0;        // --test-burn-us
  uint64_t drop_every = 0;    // --test-drop-every
  uint64_t judged_steps = 0;

  // The process woke with work to do; first: also the start of the first period's CPU count.
  void woke(bool first) {
    if (!own) return;
    work_start_ns = abs_monotonic_ns();
    if (first) cpu_mark_ns = thread_cpu_ns();
  }

  void burn() const {
    const int64_t until = thread_cpu_ns() + burn_ns;
    while (thread_cpu_ns() < until) {
    }
  }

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
    if (!harness) return;
    abs_hil_ack_t a{seq, flags, frames, static_cast<uint16_t>(deadline_misses > 0xFFFFu ? 0xFFFFu : deadline_misses)};
    abs_can_frame_t f;
    abs_encode_hil_ack(&a, ack_counter, &f);
    ack_counter = static_cast<uint16_t>((ack_counter + 1u) & 0xFu);
    send(f);
    cache[cache_n] = f;
  }

  void bind() {
    abs_bcu_task_init(&task, &bcu, tx, 8, 0xFFFFu);
    abs_bcu_task_set_end_id(&task, ABS_ID_HIL_TICK);  // never the firmware's
  }

  // Drains the bus into the firmware up to the next HIL_TICK; true when one
  // ended the drain (its seq in tick_seq). Without the harness, and when it
  // does not decode, a tick is dropped and the drain goes on.
  bool drain_to_tick() {
    while (!abs_proc::g_stop) {
      const abs_bcu_task_drain_t r = abs_bcu_task_drain(&task);
      if (r == ABS_BCU_TASK_DRAIN_EMPTY) return false;
      if (r == ABS_BCU_TASK_DRAIN_LIMIT) continue;
      abs_hil_tick_t t;
      uint16_t ctr;
      if (!harness || abs_decode_hil_tick(&task.end_frame, &t, &ctr) != ABS_MSG_OK) continue;
      tick_seq = t.seq;
      return true;
    }
    return false;
  }

  // One period: the step, its answer, telemetry. judged: a period the BCU's own
  // figures count (stepped on a tick, or on its timer without the harness; not
  // the timer steps of a lost plant).
  void step(uint16_t seq, uint16_t flags, bool judged) {
    const bool drop = judged && drop_every > 0 && (++judged_steps % drop_every) == 0;
    const uint32_t refused0 = task.tx_refused, errors0 = send_errors;
    if (drop) hal_linux_can_attach(nullptr);  // test hook: this period's frames never reach the transport
    // an overrun (hal_time_take_overruns): the step's own CPU time over the period,
    // shown by ABS_STATUS_OVERRUN in a later status frame; the host's preemption
    // and late wake-ups are deadline misses instead, not the BCU's
    const int64_t step_cpu0 = thread_cpu_ns();
    if (burn_ns > 0) burn();
    abs_bcu_task_step(&task, dt);
    if (thread_cpu_ns() - step_cpu0 > static_cast<int64_t>(period_us) * 1000) {
      hal_linux_time_overrun();
      ++overruns;
    }
    for (uint16_t i = 0; i < task.tx_n; ++i) cache[i] = task.tx[i];
    cache_n = task.tx_n;
    send_ack(seq, flags, task.tx_n);
    if (drop) hal_linux_can_attach(can);
    const int64_t answered_ns = own ? abs_monotonic_ns() : 0;
    const bool answered = task.tx_refused == refused0 && send_errors == errors0;
    last_seq = harness ? seq : -1;  // no harness: telemetry carries no plant period
    hal_linux_time_tick();
    publish_telemetry();
    if (!own) return;  // without --self-timing the period reads no other clock of its own
    const int64_t cpu = thread_cpu_ns();
    if (judged) own->add(cpu - cpu_mark_ns, answered_ns - work_start_ns, answered);
    cpu_mark_ns = cpu;
    work_start_ns = abs_monotonic_ns();  // a tick queued behind this one starts now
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
    m.frames_rejected = static_cast<int32_t>(task.rx_refused);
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
    b.woke(true);
    if (b.drain_to_tick()) return b.tick_seq;
  }
  return -1;
}

// One loop for both modes. Every HIL_TICK is one BCU period: the frames that
// came before it are fed to the firmware, then it steps and answers, in the
// order they come off the bus (ticks queued behind a stall are each stepped,
// so the firmware sees every plant period once, as in lockstep). A repeated
// tick is the plant's lockstep re-send: the cached answer goes out again.
// Real time only: when no tick arrives for tick_timeout_ns (the plant is lost
// or stalled that long), the BCU steps on its own 1 ms timer with what it has,
// as a DSP would, and says Stale in its ack; each such step is a deadline miss.
void run_loop(Bcu& b, bool realtime, int64_t tick_timeout_ns) {
  b.prepare(0);
  int32_t first = wait_first_tick(b);
  if (first < 0) return;
  const int64_t T = static_cast<int64_t>(b.period_us) * 1000LL;
  int64_t s_last = first;  // unwrapped
  b.step(static_cast<uint16_t>(first), 0, true);
  b.prepare(s_last + 1);
  int64_t last_step_ns = abs_monotonic_ns();
  bool lost = false;
  while (!abs_proc::g_stop) {
    // lockstep: wake now and then to notice a stop; real time: the tick time-out,
    // then every period on the timer while the plant stays silent
    const int64_t wake = realtime ? last_step_ns + (lost ? T : tick_timeout_ns) : abs_monotonic_ns() + 200000000LL;
    abs_can_transport_wait(b.can, wake);
    b.woke(false);
    bool ticked = false;
    while (!abs_proc::g_stop && b.drain_to_tick()) {
      const uint16_t seq = b.tick_seq;
      if (seq == static_cast<uint16_t>(b.last_seq)) {  // the plant timed out and re-sent: answer again
        b.resend_cached();
        continue;
      }
      const int64_t s = s_last + static_cast<int16_t>(static_cast<uint16_t>(seq - static_cast<uint16_t>(s_last)));
      if (s <= s_last) continue;  // older than a period already answered
      if (s != s_last + 1) ++b.ticks_gap;
      s_last = s;
      b.step(seq, 0, true);
      b.prepare(s_last + 1);
      ticked = true;
    }
    const int64_t now = abs_monotonic_ns();
    if (ticked) {
      if (lost) std::fprintf(stderr, "%s: the plant's ticks are back at period %" PRId64 "\n", kProg, s_last);
      lost = false;
      last_step_ns = now;
    } else if (realtime && !abs_proc::g_stop && now >= wake) {
      if (!lost) {
        std::fprintf(stderr, "%s: no tick for %.1f ms after period %" PRId64 ": stepping on the BCU's own timer\n",
                     kProg, static_cast<double>(now - last_step_ns) / 1e6, s_last);
      }
      lost = true;
      ++b.deadline_misses;
      b.step(static_cast<uint16_t>(b.last_seq), ABS_HIL_ACK_STALE, false);
      last_step_ns = now;
    }
  }
}

// --no-harness: the BCU on its own clock, as on the DSP. Frames are taken as
// they arrive; one step per period at absolute deadlines t0 + kT; a wake-up
// more than T/2 late counts as a deadline miss and re-bases the clock.
void run_free(Bcu& b) {
  const int64_t T = static_cast<int64_t>(b.period_us) * 1000LL;
  int64_t next = abs_monotonic_ns() + T;
  int64_t s = 0;
  b.prepare(0);
  b.woke(true);
  while (!abs_proc::g_stop) {
    for (;;) {
      (void)b.drain_to_tick();  // without the harness drain_to_tick drops every HIL_TICK
      if (abs_proc::g_stop || abs_monotonic_ns() >= next) break;
      abs_can_transport_wait(b.can, next);
    }
    if (abs_proc::g_stop) break;
    const int64_t late = abs_monotonic_ns() - next;
    if (late > T / 2) {
      ++b.deadline_misses;
      next += late;
    }
    b.woke(false);
    b.step(static_cast<uint16_t>(s & 0xFFFF), 0, true);
    ++s;
    b.prepare(s);
    next += T;
  }
}

// The command line (CLI11); parse_command_line returns -1 when the run may go on.
struct Options {
  abs_proc::BusOptions bus;
  std::string params, algorithm, telemetry_url, telemetry_channel = "ABS_BCU";
  bool telemetry_off = false, no_harness = false;
  int rt_priority = 80;
  long tick_timeout_ms = 20;
  int cpu = -1;
  std::string self_timing;
  long burn_us = 0, drop_every = 0;
};

int parse_options(int argc, char** argv, Options& o) {
  CLI::App app{"abs-bcu"};
  abs_proc::keep_last_value(app);
  abs_proc::add_bus_options(app, o.bus);
  app.add_option("params", o.params);
  app.add_option("--algorithm", o.algorithm);
  app.add_option("--telemetry-url", o.telemetry_url);
  app.add_option("--telemetry-channel", o.telemetry_channel);
  app.add_flag("--no-telemetry", o.telemetry_off);
  app.add_option("--rt-priority", o.rt_priority);
  app.add_option("--tick-timeout-ms", o.tick_timeout_ms);
  app.add_option("--cpu", o.cpu);
  app.add_flag("--no-harness", o.no_harness);
  app.add_option("--self-timing", o.self_timing);
  app.add_option("--test-burn-us", o.burn_us);
  app.add_option("--test-drop-every", o.drop_every);
  if (const int rc = abs_proc::parse_command_line(app, argc, argv, kProg, usage); rc >= 0) return rc;
  if (o.params.empty()) return usage();
  if (!abs_proc::check_bus_options(kProg, o.bus)) return 2;
  return -1;
}

// The BCU's parameters, period and restart hooks from its parameter file.
// Returns false (after saying why) when the file cannot configure a BCU.
bool configure(Bcu& b, const Options& o, abs_bcu_params_t& params) {
  try {
    const abs_hil::BcuProcessSetup setup = abs_hil::bcu_process_setup(o.params, o.algorithm, {});
    params = setup.params;
    static abs_hil::BcuRestartSchedule faults(setup.restarts, setup.config.period_s);
    if (faults.any()) b.faults = &faults;
    b.params = params;
    b.dt_s = setup.config.period_s;
    b.dt = static_cast<float>(setup.config.period_s);
    b.period_us = static_cast<uint32_t>(std::lround(setup.config.period_s * 1e6));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProg, e.what());
    return false;
  }
  return true;
}

// The bus, the telemetry and the HAL; returns 0, or the exit status when one cannot start.
int open_io(Bcu& b, const Options& o, abs_can_transport_t& can) {
  abs_proc::open_transport(kProg, o.bus,
                           {ABS_ID_RDU_SENSOR_A, ABS_ID_RDU_SENSOR_B, ABS_ID_EMAC_FB_BASE, ABS_ID_EMAC_FB_BASE + 1,
                            ABS_ID_EMAC_FB_BASE + 2, ABS_ID_EMAC_FB_BASE + 3, ABS_ID_PILOT_DEMAND, ABS_ID_HIL_TICK},
                           &can);
  b.can = &can;
  if (!o.telemetry_off) {
    if (!o.telemetry_url.empty()) {
      char err[512];
      b.telemetry = abs_lcm_open_checked(o.telemetry_url.c_str(), err, sizeof err);
      if (!b.telemetry) { std::fprintf(stderr, "%s: telemetry: %s\n", kProg, err); return 3; }
    } else {
      b.telemetry = abs_can_transport_lcm(&can);  // LCM transport: same instance; SocketCAN: none
      b.telemetry_direct = abs_can_transport_lcm_direct(&can);
    }
  }
  b.telemetry_channel = o.telemetry_channel;
  hal_linux_fault_set_log_name(kProg);
  hal_linux_can_attach(&can);
  hal_fault_init();
  if (hal_can_init(1000000u) != HAL_CAN_OK || !hal_time_start(b.period_us)) {
    std::fprintf(stderr, "%s: HAL init failed\n", kProg);
    return 3;
  }
  if (!o.bus.lockstep()) hal_watchdog_start();  // in lockstep the plant sets the pace: nothing to supervise
  return 0;
}

// The counters at the end, and the self-timing record (--self-timing); the exit status.
int report_stop(const Bcu& b, const Options& o, abs_hil::BcuOwnSamples& own) {
  std::fprintf(stderr,
               "%s: stopped after %" PRIu32 " steps: %" PRIu32 " frames accepted, %" PRIu32 " refused, "
               "%" PRIu32 " command frames, %" PRIu32 " deadline misses, %" PRIu32 " watchdog misses, "
               "%" PRIu32 " tick gaps, %" PRIu32 " send errors, %" PRIu32 " restarts (bcu_restart faults), "
               "%" PRIu32 " overruns\n",
               kProg, hal_time_periods(), b.bcu.cnt.frames_ok, b.task.rx_refused, b.bcu.cnt.cmd_frames_sent,
               b.deadline_misses, hal_linux_watchdog_misses(), b.ticks_gap, b.send_errors + b.task.tx_refused, b.restarts,
               b.overruns);
  if (b.own) {
    abs_hil::BcuOwnTiming t = own.summary();
    t.burn_us = static_cast<double>(o.burn_us);
    t.drop_every = b.drop_every;
    abs_hil::judge_bcu_own(t);
    std::fputs(abs_hil::bcu_own_line(t).c_str(), stderr);
    FILE* f = std::fopen(o.self_timing.c_str(), "w");
    const std::string text = abs_hil::json_text(abs_hil::bcu_own_json(t));
    if (!f || std::fputs(text.c_str(), f) < 0 || std::fclose(f) != 0) {
      std::fprintf(stderr, "%s: cannot write %s: %s\n", kProg, o.self_timing.c_str(), std::strerror(errno));
      return 3;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int rc = parse_options(argc, argv, o); rc >= 0) return rc;
  abs_proc::install_signals();

  static Bcu b;  // static: the BCU state stays in locked, pre-faulted memory
  abs_bcu_params_t params;
  if (!configure(b, o, params)) return 2;
  if (o.no_harness && o.bus.lockstep()) {
    std::fprintf(stderr, "%s: --no-harness needs --mode realtime (without ticks there is no lockstep)\n", kProg);
    return 2;
  }
  b.harness = !o.no_harness;
  b.bind();
  if (o.burn_us < 0 || o.burn_us > 100000 || o.drop_every < 0) {
    std::fprintf(stderr, "%s: --test-burn-us takes 0..100000, --test-drop-every 0 (off) or more\n", kProg);
    return 2;
  }
  b.burn_ns = o.burn_us * 1000L;
  b.drop_every = static_cast<uint64_t>(o.drop_every);
  // 10 min of 1 ms periods, reserved before the run (nothing without --self-timing)
  static abs_hil::BcuOwnSamples own(o.self_timing.empty() ? 0u : 600000u);
  if (!o.self_timing.empty()) b.own = &own;
  if (o.tick_timeout_ms < 1) { std::fprintf(stderr, "%s: --tick-timeout-ms must be at least 1\n", kProg); return 2; }

  if (!o.bus.lockstep()) {
    char warn[512];
    if (!hal_linux_pin_cpu(o.cpu, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
    if (!hal_linux_rt_setup(o.rt_priority, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
  }
  static abs_can_transport_t can;
  if (const int rc = open_io(b, o, can); rc != 0) return rc;
  if (!abs_bcu_init(&b.bcu, &params)) {
    std::fprintf(stderr, "%s: the firmware refused the parameters (ABS_FAULT_CONFIG): braking on the built-in set (NSMCR, declared dry)\n", kProg);
  }
  std::fprintf(stderr, "%s: %s, %s over %s%s%s, period %u us, telemetry %s\n", kProg,
               abs_algorithm_name(params.algorithm), o.bus.mode.c_str(), o.bus.transport.c_str(),
               o.bus.transport == "socketcan" ? " " : "", o.bus.transport == "socketcan" ? o.bus.iface.c_str() : "",
               b.period_us, (b.telemetry || b.telemetry_direct) ? b.telemetry_channel.c_str() : "off");

  if (o.no_harness) {
    run_free(b);
  } else {
    run_loop(b, !o.bus.lockstep(), o.tick_timeout_ms * 1000000LL);
  }
  const int rc = report_stop(b, o, own);
  if (rc != 0) return rc;
  if (b.telemetry && b.telemetry != abs_can_transport_lcm(&can)) lcm_destroy(b.telemetry);
  abs_can_transport_close(&can);
  return 0;
}
