// The plant process (abs-plant): abs_hil::run_closed_loop with BusLink, the
// link that puts each period's plant frames on a bus and waits for the BCU's.
//
// Per period the driver runs (hil/include/abs_hil/closed_loop.hpp):
//   state -> stop check -> [faults: begin_period, plant] -> measure ->
//   [faults: sensors] -> sensor frames -> [faults: to_bcu] -> BusLink::exchange
//   -> [faults: to_plant] -> PlantNodes::receive -> EMAC-held commands ->
//   Scorer::sample -> BusLink::period_done (trace row, plant state) -> Plant::step
// BusLink::exchange sends the frames (RDU_SENSOR_A last, then HIL_TICK) and
// takes the BCU's frames until HIL_ACK answers this period:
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
#include "plant_process.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm.h>

#include "abs_hil/bcu_params.hpp"
#include "abs_hil/closed_loop.hpp"
#include "abs_hil/rt_timing.hpp"
#include "abs_hil/trace.hpp"
#include "abs_plant/oracle.hpp"

extern "C" {
#include "abs_lcm_bcu_telemetry_t.h"
#include "abs_lcm_plant_state_t.h"
#include "hal_linux/hal_linux.h"
#include "hal_linux/lcm_transport.h"
}

namespace abs_plant_proc {

namespace {

const char* kProg = "abs-plant";

struct TraceRow {
  uint64_t k;
  abs_plant::PlantState st;
  double held[4];
  bool caution;  // the cockpit caution of the last BCU_STATUS (trace column caution)
};

struct Telemetry {
  bool valid = false;
  int32_t seq = -1;
  abs_lcm_bcu_telemetry_t m;
};

constexpr size_t kTelRing = 4096;
constexpr size_t kSeqRing = 4096;

class BusLink : public abs_hil::BcuLink {
 public:
  const Options& o;
  const bool lockstep;
  const int n;
  const int64_t T;   // period, ns
  const long guard_us;
  const float g2;
  abs_can_transport_t* can = nullptr;
  lcm_t* lcm_pub = nullptr;  // state + telemetry
  bool direct = false;       // state published on the bus's own udpm socket
  bool separate_lcm = false; // telemetry on an LCM instance of its own (pumped every period)
  std::ostream* tf = nullptr;  // the trace: the file in lockstep, memory in real time
  std::vector<abs_can_frame_t> rx;  // this period's BCU frames as they came off the bus

  // this period's accumulators
  unsigned frames_rx = 0;
  bool answered = false;
  int expected_frames = 0;
  uint16_t cur_seq = 0;
  uint16_t tick_counter = 0;
  std::vector<abs_can_frame_t> out;
  std::string failure_;

  // timing (real time)
  bool started = false;
  int64_t t0 = 0, wall_start = 0;
  abs_hil::RtTiming rt;
  uint64_t late_run = 0;
  std::vector<int64_t> send_ns = std::vector<int64_t>(kSeqRing, 0);
  std::vector<uint8_t> seq_answered = std::vector<uint8_t>(kSeqRing, 0);
  std::vector<double> latency_us;
  std::vector<double> wake_late_us;
  uint32_t bcu_misses = 0;
  bool ready_seen = false;
  uint64_t acks_stale = 0, acks_current = 0, acks_other = 0;

  std::vector<Telemetry> tel = std::vector<Telemetry>(kTelRing);
  bool telemetry_seen = false;
  std::deque<TraceRow> pending;  // trace rows wait for the BCU's telemetry of their period

  // free-running: the BCU judged from its frames
  uint64_t cur_k = 0;
  int64_t rdu_period[16];          // plant period that last sent RDU_SENSOR_A with this counter (-1: none)
  std::vector<double> cmd_age;     // periods, per BCU_CMD at arrival
  uint64_t cmd_unmatched = 0;
  std::vector<double> status_gap_ms;
  int64_t last_status_ns = 0;

  BusLink(const Options& opt, const abs_hil::Scenario& sc)
      : o(opt),
        lockstep(opt.bus.lockstep()),
        n(sc.aircraft.n_wheels),
        T(std::llround(sc.simulation.bcu_period_s * 1e9)),
        guard_us(opt.guard_us < 0 ? static_cast<long>(T / 4000) : opt.guard_us),
        g2(float(sc.aircraft.cb * sc.aircraft.l0 / (2.0 * M_PI))) {
    for (int64_t& p : rdu_period) p = -1;
    rx.reserve(64);
    const uint64_t max_periods = static_cast<uint64_t>(std::ceil(sc.t_max / sc.simulation.bcu_period_s));
    latency_us.reserve(max_periods);  // no reallocation inside the loop
    cmd_age.reserve(max_periods);
    status_gap_ms.reserve(max_periods / 4 + 16);
    wake_late_us.reserve(max_periods);
  }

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
    if (o.free_running) {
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
    // BCU frames: handed to the driver (which applies the fault injector);
    // frames_rx counts what the bus delivered, against the ack's frame count
    ++frames_rx;
    rx.push_back(f);
  }

  void drain() {
    abs_can_frame_t f;
    while (abs_can_transport_receive(can, &f) == HAL_CAN_OK) on_frame(f);
  }

  void pump_separate() {
    if (!separate_lcm) return;
    while (lcm_handle_timeout(lcm_pub, 0) > 0) {}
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

  void publish_plant_state(const abs_lcm_plant_state_t& m) {
    if (lcm_pub) {
      abs_lcm_plant_state_t_publish(lcm_pub, o.state_channel.c_str(), &m);
    } else if (direct) {
      static unsigned char buf[1400];
      const int nb = abs_lcm_plant_state_t_encode(buf, 0, static_cast<int>(sizeof buf), &m);
      if (nb > 0) abs_can_transport_lcm_publish(can, o.state_channel.c_str(), buf, static_cast<size_t>(nb));
    }
  }

  bool have_telemetry(uint64_t k) const {
    const Telemetry& t = tel[static_cast<size_t>(k & 0xFFFFu) % kTelRing];
    return t.valid && t.seq == static_cast<int32_t>(k & 0xFFFFu);
  }

  void write_row(const TraceRow& row) {
    const Telemetry& t = tel[static_cast<size_t>(row.k & 0xFFFFu) % kTelRing];
    const bool have = have_telemetry(row.k);
    abs_hil::TraceBcuSignals sig[abs_plant::kMaxWheels];
    if (have) {
      const auto& m = t.m;
      for (int w = 0; w < n; ++w)
        sig[w] = abs_hil::TraceBcuSignals{m.lambda_ref[w], m.x2d_pa[w], m.u_radps[w], m.d1_hat[w], m.d2_hat[w],
                                          m.f1[w], m.g1[w], m.triggered[w] != 0, int(m.mode[w])};
    }
    abs_hil::write_trace_row(*tf, row.st, n, row.held, have ? sig : nullptr, g2, row.caution);
  }

  void flush_rows(uint64_t k_now, bool all) {
    while (!pending.empty()) {
      const TraceRow& row = pending.front();
      if (!have_telemetry(row.k) && !all && k_now - row.k < 200) break;
      write_row(row);
      pending.pop_front();
    }
  }

  // --- abs_hil::BcuLink ---
  void restart_bcu() override {}  // abs-bcu re-initialises its firmware itself (its own injector)

  std::string failure() const override { return failure_; }

  bool exchange(uint64_t k, const abs_plant::PlantState& st, const std::vector<abs_can_frame_t>& frames,
                std::vector<abs_can_frame_t>& from_bcu) override {
    if (!started) {
      started = true;
      t0 = abs_monotonic_ns() + 5000000LL;
      wall_start = abs_monotonic_ns();
      // BCU_STATUS cadence is judged from the plant's first period: before
      // it the plant was not reading the bus in time, so a gap there is not
      // the BCU's
      last_status_ns = 0;
    }
    frames_rx = 0; answered = false; expected_frames = 0;
    rx.clear();  // frames drained outside a period (before the first) are not this period's
    cur_seq = static_cast<uint16_t>(k & 0xFFFFu);
    cur_k = k;
    out.clear();
    for (const abs_can_frame_t& f : frames)
      if (f.id != ABS_ID_RDU_SENSOR_A) out.push_back(f);
    for (const abs_can_frame_t& f : frames)
      if (f.id == ABS_ID_RDU_SENSOR_A) {
        out.push_back(f);
        if (o.free_running) rdu_period[f.data[1] & 0xFu] = static_cast<int64_t>(k);  // its alive counter
      }
    if (!o.free_running) {
      abs_hil_tick_t tick{cur_seq};
      abs_can_frame_t tf_tick;
      abs_encode_hil_tick(&tick, tick_counter, &tf_tick);
      tick_counter = static_cast<uint16_t>((tick_counter + 1u) & 0xFu);
      out.push_back(tf_tick);
    }

    if (!lockstep) {
      const int64_t due = t0 + static_cast<int64_t>(k) * T;
      const int64_t late = hal_linux_sleep_until_ns(due, o.spin_us * 1000LL, &abs_proc::g_stop);
      wake_late_us.push_back(static_cast<double>(late) / 1000.0);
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
    if (abs_proc::g_stop) { failure_ = "interrupted"; return false; }
    const size_t slot = cur_seq % kSeqRing;
    seq_answered[slot] = 0;
    send_ns[slot] = abs_monotonic_ns();
    for (const abs_can_frame_t& f : out) send(f);

    if (lockstep) {
      if (!wait_answer(abs_monotonic_ns() + o.timeout_ms * 1000000LL)) {
        if (abs_proc::g_stop) { failure_ = "interrupted"; return false; }
        std::fprintf(stderr, "%s: no answer to period %" PRIu64 " within %d ms: re-sending once\n", kProg, k,
                     o.timeout_ms);
        for (const abs_can_frame_t& f : out) send(f);
        if (!wait_answer(abs_monotonic_ns() + o.timeout_ms * 1000000LL)) {
          char buf[512];
          if (answered)
            std::snprintf(buf, sizeof buf,
                          "period %" PRIu64 " (t = %.3f s) was answered but %u of %d BCU frames arrived "
                          "after a re-send: frames lost on the bus",
                          k, st.t, frames_rx, expected_frames);
          else
            std::snprintf(buf, sizeof buf,
                          "the BCU did not answer period %" PRIu64 " (t = %.3f s) within 2 x %d ms "
                          "(sent, timed out, re-sent once, timed out): is abs-bcu still running?",
                          k, st.t, o.timeout_ms);
          failure_ = abs_proc::g_stop ? "interrupted" : buf;
          return false;
        }
      }
    } else if (o.free_running) {
      // no answer to wait for: take what arrives until the guard
      const int64_t guard_end = t0 + static_cast<int64_t>(k + 1) * T - guard_us * 1000LL;
      (void)wait_answer(guard_end, send_ns[slot] + o.answer_spin_us * 1000LL);
      if (abs_proc::g_stop) { failure_ = "interrupted"; return false; }
    } else {
      const int64_t guard_end = t0 + static_cast<int64_t>(k + 1) * T - guard_us * 1000LL;
      if (!wait_answer(guard_end, send_ns[slot] + o.answer_spin_us * 1000LL)) {
        ++rt.late_answers;
        rt.longest_late_run = std::max(rt.longest_late_run, ++late_run);
      } else {
        late_run = 0;
      }
      if (abs_proc::g_stop) { failure_ = "interrupted"; return false; }
    }
    pump_separate();
    from_bcu.insert(from_bcu.end(), rx.begin(), rx.end());
    rx.clear();
    return true;
  }

  void period_done(const abs_hil::PeriodDone& d) override {
    if (tf && (d.k % static_cast<uint64_t>(o.trace_every) == 0)) {
      TraceRow row{d.k, d.st, {d.held[0], d.held[1], d.held[2], d.held[3]},
                   d.nodes.status_seen() && (d.nodes.status().status_word & ABS_STATUS_CAUTION) != 0u};
      pending.push_back(row);
    }
    if (tf) flush_rows(d.k, false);
    if (o.publish_state && (lcm_pub || direct)) {
      abs_lcm_plant_state_t m;
      std::memset(&m, 0, sizeof m);
      m.utime = send_ns[cur_seq % kSeqRing] / 1000;
      m.period = static_cast<int32_t>(d.k);
      m.t = d.st.t; m.V = d.st.V; m.s = d.st.s; m.ax = d.st.ax;
      m.segment = static_cast<int8_t>(d.st.segment);
      m.n_wheels = static_cast<int8_t>(n);
      const uint16_t modes = d.nodes.status_seen() ? d.nodes.status().wheel_modes : 0u;
      for (int w = 0; w < n; ++w) {
        const auto& ws = d.st.wheel[w];
        m.w[w] = ws.w; m.slip[w] = ws.slip; m.mu[w] = ws.mu; m.P[w] = ws.P;
        m.w_cmd[w] = d.held[w]; m.w_act[w] = ws.w_act; m.N_m[w] = ws.N_m;
        m.bcu_modes[w] = static_cast<int8_t>((modes >> (2 * w)) & 3u);
      }
      publish_plant_state(m);
    }
  }
};

BusLink* g_link = nullptr;
std::string g_bcu_channel = "ABS_BCU";

void on_telemetry(const lcm_recv_buf_t*, const char*, const abs_lcm_bcu_telemetry_t* m, void*) {
  if (!g_link || m->seq < 0) return;
  g_link->telemetry_seen = true;
  Telemetry& t = g_link->tel[static_cast<size_t>(m->seq) % kTelRing];
  if (t.valid && t.seq == m->seq) return;  // keep the step that answered the tick first
  t.valid = true;
  t.seq = m->seq;
  t.m = *m;
}

// Direct udpm mode: messages on channels other than the bus, from inside the receive.
void on_direct(const char* channel, const void* payload, size_t len, void*) {
  if (g_bcu_channel != channel) return;
  abs_lcm_bcu_telemetry_t m;
  if (abs_lcm_bcu_telemetry_t_decode(payload, 0, static_cast<int>(len), &m) < 0) return;
  on_telemetry(nullptr, channel, &m, nullptr);
  abs_lcm_bcu_telemetry_t_decode_cleanup(&m);
}

// The parameter set, byte for byte, with the layout fingerprint the target checks.
void send_pil_params(BusLink& link, const abs_bcu_params_t& bcu_params) {
  const auto* bytes = reinterpret_cast<const uint_least8_t*>(&bcu_params);
  const uint16_t size = static_cast<uint16_t>(sizeof bcu_params);
  const uint32_t layout = abs_pil_params_layout();
  const uint16_t sum = abs_pil_fletcher16(bytes, size);
  abs_can_frame_t f;
  abs_frame_begin(&f, ABS_ID_PIL_PARAM_BEGIN, 8u);
  abs_frame_put_u16le(&f, 0u, size);
  abs_frame_put_u16le(&f, 2u, static_cast<uint16_t>(layout & 0xFFFFu));
  abs_frame_put_u16le(&f, 4u, static_cast<uint16_t>(layout >> 16));
  abs_frame_put_u16le(&f, 6u, sum);
  link.send(f);
  for (uint16_t off = 0; off < size; off = static_cast<uint16_t>(off + ABS_PIL_PARAM_CHUNK)) {
    abs_can_frame_t d;
    abs_frame_begin(&d, ABS_ID_PIL_PARAM_DATA, 8u);
    abs_frame_put_u16le(&d, 0u, off);
    for (uint16_t j = 0; j < ABS_PIL_PARAM_CHUNK && off + j < size; ++j) {
      abs_frame_put_octet(&d, static_cast<uint16_t>(2u + j), bytes[off + j]);
    }
    link.send(d);
  }
  std::fprintf(stderr, "%s: parameter set sent (%u bytes, layout %08x)\n", kProg, static_cast<unsigned>(size),
               static_cast<unsigned>(layout));
}

// The timing figures of a real-time run into rt (judged) and the record.
void finish_timing(BusLink& link, abs_hil::RunRecord& rec, double wall_s, double dt, uint32_t status_every) {
  abs_hil::RtTiming& rt = link.rt;
  rt.periods = rec.periods;
  rt.period_us = static_cast<double>(link.T) / 1000.0;
  rt.bcu_timer_steps = link.bcu_misses;
  rt.latency_samples = link.latency_us.size();
  rt.latency_p50_us = abs_hil::percentile(link.latency_us, 0.50);
  rt.latency_p99_us = abs_hil::percentile(link.latency_us, 0.99);
  rt.latency_max_us =
      link.latency_us.empty() ? -1.0 : *std::max_element(link.latency_us.begin(), link.latency_us.end());
  rt.wake_late_p50_us = abs_hil::percentile(link.wake_late_us, 0.50);
  rt.wake_late_p99_us = abs_hil::percentile(link.wake_late_us, 0.99);
  rt.wake_late_max_us =
      link.wake_late_us.empty() ? -1.0 : *std::max_element(link.wake_late_us.begin(), link.wake_late_us.end());
  rt.wall_s = wall_s;
  if (link.o.free_running) {
    rt.free_running = true;
    rt.bcu_timer_steps = 0;  // no HIL_ACK: the BCU's own count is not known
    rt.cmd_samples = link.cmd_age.size();
    rt.cmd_unmatched = link.cmd_unmatched;
    rt.cmd_age_p50 = abs_hil::percentile(link.cmd_age, 0.50);
    rt.cmd_age_p99 = abs_hil::percentile(link.cmd_age, 0.99);
    rt.cmd_age_max = link.cmd_age.empty() ? -1.0 : *std::max_element(link.cmd_age.begin(), link.cmd_age.end());
    rt.stale_commands = static_cast<uint64_t>(
        std::count_if(link.cmd_age.begin(), link.cmd_age.end(), [](double a) { return a >= 2.0; }));
    rt.status_frames = link.status_gap_ms.size() + (link.last_status_ns != 0 ? 1u : 0u);
    rt.status_interval_p50_ms = abs_hil::percentile(link.status_gap_ms, 0.50);
    rt.status_interval_p99_ms = abs_hil::percentile(link.status_gap_ms, 0.99);
    rt.status_interval_max_ms = link.status_gap_ms.empty()
                                    ? -1.0
                                    : *std::max_element(link.status_gap_ms.begin(), link.status_gap_ms.end());
    double sum = 0.0;
    uint64_t silences = 0;
    const double nominal_ms = static_cast<double>(status_every) * dt * 1e3;
    for (double g : link.status_gap_ms) {
      sum += g;
      if (g > 3.0 * nominal_ms) ++silences;
    }
    rt.bcu_silences = silences;
    rt.bcu_period_est_us = link.status_gap_ms.empty()
                               ? -1.0
                               : sum / static_cast<double>(link.status_gap_ms.size()) / status_every * 1e3;
  }
  abs_hil::judge(rt);
  rec.deadline_misses = static_cast<int64_t>(rt.deadline_misses);
  rec.latency_p50_us = rt.latency_p50_us;
  rec.latency_p99_us = rt.latency_p99_us;
  rec.latency_max_us = rt.latency_max_us;
  rec.has_timing = true;
  rec.timing = rt;
}

bool write_file(const std::string& path, const std::string& body) {
  if (path.empty()) return true;
  std::ofstream out(path);
  if (!out) { std::fprintf(stderr, "%s: cannot write %s\n", kProg, path.c_str()); return false; }
  out << body;
  return true;
}

// The scenario, the algorithm and the BCU's parameters (validated as abs-sim does);
// returns false after saying why when they do not load.
bool configure(const Options& o, abs_hil::Scenario& sc, std::string& alg, uint32_t& status_every,
               abs_bcu_params_t& bcu_params) {
  try {
    sc = abs_hil::load_scenario(o.scenario);
    if (o.substeps > 0) sc.simulation.substeps = o.substeps;
    alg = o.algorithm.empty() ? sc.controller.algorithm : o.algorithm;
    bcu_params = abs_hil::bcu_params_from_scenario(sc, alg);  // same validation as abs-sim
    status_every = bcu_params.status_every_periods;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProg, e.what());
    return false;
  }
  return true;
}

// The bus and the telemetry (its own LCM instance, the transport's, or none);
// returns 0, or the exit status when the telemetry cannot be opened.
int open_io(const Options& o, BusLink& link, abs_can_transport_t& can) {
  abs_proc::open_transport(kProg, o.bus,
                           {ABS_ID_BCU_CMD_A, ABS_ID_BCU_CMD_B, ABS_ID_BCU_STATUS, ABS_ID_HIL_ACK}, &can);
  link.can = &can;
  if (!o.telemetry_url.empty()) {
    char err[512];
    link.lcm_pub = abs_lcm_open_checked(o.telemetry_url.c_str(), err, sizeof err);
    if (!link.lcm_pub) { std::fprintf(stderr, "%s: telemetry: %s\n", kProg, err); return 3; }
  } else {
    link.lcm_pub = abs_can_transport_lcm(&can);
  }
  link.direct = !link.lcm_pub && abs_can_transport_lcm_direct(&can);
  g_bcu_channel = o.bcu_channel;
  if (link.direct) abs_can_transport_lcm_set_handler(&can, on_direct, nullptr);
  if (link.lcm_pub) {
    abs_lcm_bcu_telemetry_t_subscription_t* s =
        abs_lcm_bcu_telemetry_t_subscribe(link.lcm_pub, o.bcu_channel.c_str(), on_telemetry, nullptr);
    if (s) abs_lcm_bcu_telemetry_t_subscription_set_queue_capacity(s, 1000);
  }
  link.separate_lcm = link.lcm_pub && link.lcm_pub != abs_can_transport_lcm(&can);
  return 0;
}

// Waits for the BCU's first frame; returns 0, or the exit status (interrupted, no BCU).
int wait_for_bcu(const Options& o, BusLink& link, abs_can_transport_t& can) {
  const abs_proc::BusOptions& bus = o.bus;
  const int64_t until = abs_monotonic_ns() + static_cast<int64_t>(o.ready_timeout_ms) * 1000000LL;
  while (!link.ready_seen && !abs_proc::g_stop && abs_monotonic_ns() < until) {
    abs_can_transport_wait(&can, std::min<int64_t>(until, abs_monotonic_ns() + 50000000LL));
    link.drain();
  }
  if (abs_proc::g_stop) { std::fprintf(stderr, "%s: interrupted while waiting for the BCU\n", kProg); return 130; }
  if (!link.ready_seen) {
    std::fprintf(stderr,
                 o.free_running
                     ? "%s: no BCU_STATUS within %.1f s on %s (channel/interface %s): is the BCU powered and on "
                       "the bus (abs-bcu --no-harness with the same --transport, --channel/--iface, --lcm-url)?\n"
                     : "%s: no BCU answered within %.1f s on %s (channel/interface %s): is abs-bcu running with the "
                       "same --transport, --channel/--iface and --lcm-url?\n",
                 kProg, o.ready_timeout_ms / 1000.0, bus.transport.c_str(),
                 bus.transport == "lcm" ? bus.channel.c_str() : bus.iface.c_str());
    return 4;
  }
  return 0;
}

// The trace's last rows: the telemetry still on its way, then the rows to the file
// (in real time they waited in memory). Returns false when the file cannot be written.
bool finish_trace(const Options& o, BusLink& link, abs_can_transport_t& can, uint64_t periods, std::ofstream& tf,
                  const std::ostringstream& trace_mem, bool lockstep) {
  const int64_t until = abs_monotonic_ns() + 300000000LL;
  while (!link.pending.empty() && link.telemetry_seen && abs_monotonic_ns() < until) {
    abs_can_transport_wait(&can, abs_monotonic_ns() + 20000000LL);
    link.drain();
    link.pump_separate();
    link.flush_rows(periods, false);
    if (link.pending.empty()) break;
    if (!link.have_telemetry(link.pending.front().k) && abs_monotonic_ns() > until - 200000000LL)
      break;  // 100 ms without this row's telemetry: give up, leave its BCU columns empty
  }
  link.flush_rows(periods, true);
  if (!lockstep) tf << trace_mem.str();
  tf.close();
  if (!tf) { std::fprintf(stderr, "%s: cannot write %s\n", kProg, o.trace.c_str()); return false; }
  return true;
}

// The timing file and its line on stderr; returns false when the file cannot be written.
bool write_timing(const Options& o, const BusLink& link, const abs_hil::RunRecord& rec, double wall_s, double dt,
                  bool lockstep) {
  const abs_proc::BusOptions& bus = o.bus;
  const double sim_s = static_cast<double>(rec.periods) * dt;
  abs_hil::Json tj;
  tj["mode"] = bus.mode;
  tj["transport"] = bus.transport;
  tj["period_us"] = abs_hil::json_fixed(link.T / 1000.0, 1);
  tj["periods"] = rec.periods;
  tj["simulated_s"] = abs_hil::json_fixed(sim_s, 4);
  tj["wall_s"] = abs_hil::json_fixed(wall_s, 4);
  tj["speed_x_realtime"] = abs_hil::json_fixed(wall_s > 0 ? sim_s / wall_s : 0.0, 3);
  if (!lockstep) {
    tj["guard_us"] = link.guard_us;
    tj["acks_in_period"] = link.acks_current;
    tj["acks_after_guard"] = link.acks_other;
    tj["acks_stale"] = link.acks_stale;
    tj["timing"] = abs_hil::timing_json(link.rt);
  }
  const std::string body = abs_hil::json_text(tj);
  const bool ok = write_file(o.timing_file, body);
  if (!lockstep)
    std::fprintf(stderr, "%s: %s", kProg, abs_hil::verdict_line(link.rt).c_str() + 2);
  else
    std::fprintf(stderr, "%s: %.2f s simulated in %.2f s wall (%.1f x real time)\n", kProg, sim_s, wall_s,
                 wall_s > 0 ? sim_s / wall_s : 0.0);
  return ok;
}

}  // namespace

int write_bcu_params(const Options& o) {
  try {
    abs_hil::Scenario sc = abs_hil::load_scenario(o.scenario);
    for (const abs_hil::FaultConfig& f : sc.faults)
      if (f.kind == "bcu_hang")
        throw std::runtime_error(o.scenario + ": a bcu_hang fault runs with the in-process BCU only (abs-sim, "
                                 "abs-campaign): a BCU process does not stop its own task");
    const std::string alg = o.algorithm.empty() ? sc.controller.algorithm : o.algorithm;
    const abs_hil::BcuConfig c = abs_hil::bcu_config_from_scenario(sc, alg);
    (void)abs_hil::bcu_firmware_params(c, "controller");  // refused here, not by the BCU
    const std::string header = "The BCU parameter set of " + o.scenario + " (abs-plant --write-bcu-params; " +
                               "docs/bcu-params.md), from " + sc.controller.parameters;
    if (!write_file(o.write_bcu_params, abs_hil::bcu_config_text(c, header))) return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProg, e.what());
    return 2;
  }
  return 0;
}

int run(const Options& o) {
  const abs_proc::BusOptions& bus = o.bus;
  abs_hil::Scenario sc;
  std::string alg;
  uint32_t status_every = 10;
  abs_bcu_params_t bcu_params{};
  if (!configure(o, sc, alg, status_every, bcu_params)) return 2;
  const double dt = sc.simulation.bcu_period_s;
  const bool lockstep = bus.lockstep();
  // before real time: the oracle and the actuator bound are whole simulated
  // stops, and run between "BCU ready" and the first period at SCHED_FIFO the
  // oracle alone held the CPU a free-running BCU shares with the plant (a
  // 25-45 ms BCU_STATUS silence under the sanitizers, docs/hil.md)
  const abs_hil::StopReferences refs = abs_hil::stop_references(sc);
  static BusLink link(o, sc);  // static: large, and reached by the LCM callbacks
  g_link = &link;

  std::ofstream tf;
  if (!o.trace.empty()) {
    tf.open(o.trace);
    if (!tf) { std::fprintf(stderr, "%s: cannot write %s\n", kProg, o.trace.c_str()); return 2; }
  }

  if (!lockstep) {
    char warn[512];
    if (!hal_linux_pin_cpu(o.cpu, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
    if (!hal_linux_rt_setup(o.rt_priority, warn, sizeof warn)) std::fprintf(stderr, "%s: %s\n", kProg, warn);
  }
  static abs_can_transport_t can;
  if (const int rc = open_io(o, link, can); rc != 0) return rc;
  if (o.pil_params) send_pil_params(link, bcu_params);
  if (const int rc = wait_for_bcu(o, link, can); rc != 0) return rc;
  std::fprintf(stderr, "%s: %s on %s, %s%s over %s, BCU ready\n", kProg, alg.c_str(), sc.name.c_str(),
               bus.mode.c_str(), o.free_running ? " (free-running)" : "", bus.transport.c_str());

  // In real time the rows go to memory and reach the file after the run: a write() of the
  // file inside the loop can block for 100 ms when another process fills the page cache
  // (the kernel throttles writers of dirty pages), and the world would pause for it.
  std::ostringstream trace_mem;
  std::ostream& trace_out = lockstep ? static_cast<std::ostream&>(tf) : static_cast<std::ostream&>(trace_mem);
  if (tf.is_open()) {
    abs_hil::write_trace_header(trace_out, link.n);
    link.tf = &trace_out;
  }

  // --- the loop ---
  const abs_hil::LoopResult res = abs_hil::run_closed_loop(sc, alg, link, o.progress, refs);
  const double wall_s = link.started ? static_cast<double>(abs_monotonic_ns() - link.wall_start) / 1e9 : 0.0;
  if (!res.completed) {
    std::fprintf(stderr, "%s: run failed: %s\n", kProg, res.failure.c_str());
    abs_can_transport_close(&can);
    return res.failure == "interrupted" ? 130 : 5;
  }
  abs_hil::RunRecord rec = res.record;
  rec.transport = bus.transport;
  rec.mode = bus.mode;
  if (!lockstep) finish_timing(link, rec, wall_s, dt, status_every);
  if (tf.is_open() && !finish_trace(o, link, can, res.periods, tf, trace_mem, lockstep)) return 2;

  const std::string text = abs_hil::summary(rec);
  bool ok = write_file(o.json, abs_hil::to_json(rec)) && write_file(o.summary_file, text);
  ok = write_timing(o, link, rec, wall_s, dt, lockstep) && ok;
  if (link.separate_lcm) lcm_destroy(link.lcm_pub);
  abs_can_transport_close(&can);
  if (!ok) return 2;
  return rec.stopped ? 0 : 1;
}

}  // namespace abs_plant_proc
