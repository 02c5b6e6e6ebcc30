// abs-replay-bcu: the BCU task of every target stepped by recorded frames, on
// the loop HAL (the engine of hil/python/abs_can/abs_can/replay.py,
// `abs-replay`; docs/hil.md).
//
// stdin: one received frame per line, in bus order: "ID DLC HEX" (ID in hex,
// HEX the DLC data bytes, e.g. "100 8 a1103a0b3a0bd01f"). Only the frames the
// BCU's receive filter passes are meant to come here (RDU, EMAC feedback,
// demand, HIL_TICK); anything else is handed to the firmware as abs-bcu's
// transport filter would not, so the driver filters.
// stdout: for every BCU period "STEP SEQ" followed by "F ID DLC HEX" for each
// frame the firmware sent in that step (BCU_CMD_*, BCU_STATUS; not HIL_ACK);
// Every HIL_TICK line gets exactly one answer: that, or "REPEAT SEQ" for a
// repeated tick (the lockstep plant's re-send, which abs-bcu answers from its
// cache), "OLD SEQ" for a tick older than one already stepped, "BAD" for a
// tick that does not decode (CRC, DLC), so the driver can align the log.
//
// The loop is abs-bcu's run_loop without a clock: frames before a tick are
// queued for the task, the tick runs its period (drain, step, send); the restart times of the BCU parameter
// file's [test_hooks] are applied as abs-bcu applies them
// (abs_hil::BcuRestartSchedule). --set KEY=VALUE overrides one tuning key of
// its [gains] (docs/bcu-params.md), e.g. to replay with a changed gain.
#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <stdexcept>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "abs_hil/bcu_config.hpp"
#include "abs_hil/bcu_restarts.hpp"

extern "C" {
#include "abs/bcu.h"
#include "app/bcu_task.h"
#include "loop_hal.h"
#include "hal_common/hil_frames.h"
#include "hal_common/slcan_codec.h"
}

namespace {

const char* kProg = "abs-replay-bcu";

int usage() {
  std::fprintf(stderr,
               "usage: abs-replay-bcu BCU_PARAMS.toml [--algorithm NAME] [--set KEY=VALUE]...\n"
               "  frames on stdin (\"ID DLC HEX\" per line), the firmware's frames per period on stdout\n");
  return 2;
}

// The BCU task of every target (hal/app/bcu_task.c) on the loop HAL (hal/loop):
// the recorded frames are what hal_can_receive hands it, each tick one period.
struct Replay {
  abs_bcu_t bcu;
  abs_bcu_task_t task;
  abs_can_frame_t tx[8];
  abs_bcu_params_t params{};
  float dt = 0.001f;
  double dt_s = 0.001;
  abs_hil::BcuRestartSchedule* faults = nullptr;
  int64_t prepared = -1;
  uint32_t restarts = 0;
  uint32_t steps = 0;

  void start() {
    abs_loop_hal_reset();
    abs_bcu_task_init(&task, &bcu, tx, 8u, ABS_LOOP_HAL_QUEUE);
  }

  void prepare(int64_t s) {
    if (!faults || s <= prepared) return;
    for (int64_t p = prepared + 1; p <= s; ++p) {
      faults->begin_period(static_cast<double>(p) * dt_s);
      if (faults->restart_bcu()) {
        abs_bcu_init(&bcu, &params);
        ++restarts;
      }
    }
    prepared = s;
  }

  bool handle(const abs_can_frame_t& f, uint16_t* seq) {
    if (f.id == ABS_ID_HIL_TICK) {
      abs_hil_tick_t t;
      uint16_t ctr;
      if (abs_decode_hil_tick(&f, &t, &ctr) != ABS_MSG_OK) return false;
      *seq = t.seq;
      return true;
    }
    if (!abs_loop_hal_put(&f)) {  // more than a queue before a tick: into the firmware now
      (void)abs_bcu_task_drain(&task);
      (void)abs_loop_hal_put(&f);
    }
    return false;
  }

  void step(uint16_t seq) {
    abs_bcu_task_period(&task, dt);  // drain, step, send; a recorded bus has no error events
    abs_can_frame_t out[8];
    const uint16_t n = abs_loop_hal_take(out, 8u);
    ++steps;
    std::printf("STEP %u\n", static_cast<unsigned>(seq));
    for (uint16_t i = 0; i < n; ++i) {
      std::printf("F %" PRIX32 " %u ", static_cast<uint32_t>(out[i].id), static_cast<unsigned>(out[i].dlc));
      for (uint16_t k = 0; k < out[i].dlc; ++k) std::printf("%02x", static_cast<unsigned>(out[i].data[k] & 0xFFu));
      std::printf("\n");
    }
  }
};

// "ID DLC HEX" -> frame; false on anything malformed.
bool parse_frame(const char* line, abs_can_frame_t* f) {
  char* end = nullptr;
  const unsigned long id = std::strtoul(line, &end, 16);
  if (end == line || id > 0x7FFul) return false;
  const char* p = end;
  const unsigned long dlc = std::strtoul(p, &end, 10);
  if (end == p || dlc > 8ul) return false;
  p = end;
  while (*p == ' ') ++p;
  std::memset(f, 0, sizeof *f);
  f->id = static_cast<uint32_t>(id);
  f->dlc = static_cast<uint16_t>(dlc);
  for (unsigned long k = 0; k < dlc; ++k) {
    const int hi = abs_hex_digit(p[2 * k]);
    const int lo = hi < 0 ? -1 : abs_hex_digit(p[2 * k + 1]);
    if (hi < 0 || lo < 0) return false;
    f->data[k] = static_cast<uint_least8_t>(hi * 16 + lo);
  }
  p += 2 * dlc;
  while (*p == ' ' || *p == '\r' || *p == '\n') ++p;
  return *p == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  std::string params, algorithm;
  std::map<std::string, double> sets;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if ((a == "--algorithm" || a == "--set") && i + 1 >= argc) {
      std::fprintf(stderr, "%s: %s needs a value\n", kProg, a.c_str());
      return 2;
    }
    if (a == "--algorithm") {
      algorithm = argv[++i];
    } else if (a == "--set") {
      const std::string kv = argv[++i];
      const auto eq = kv.find('=');
      char* end = nullptr;
      const double v = eq == std::string::npos ? 0.0 : std::strtod(kv.c_str() + eq + 1, &end);
      if (eq == std::string::npos || eq == 0 || end == kv.c_str() + eq + 1 || *end != '\0') {
        std::fprintf(stderr, "%s: --set wants KEY=NUMBER, got '%s'\n", kProg, kv.c_str());
        return 2;
      }
      sets[kv.substr(0, eq)] = v;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "%s: unknown option %s\n", kProg, a.c_str());
      return usage();
    } else if (params.empty()) {
      params = a;
    } else {
      return usage();
    }
  }
  if (params.empty()) return usage();

  static Replay r;
  try {
    const abs_hil::BcuProcessSetup setup = abs_hil::bcu_process_setup(params, algorithm, sets);
    r.params = setup.params;
    static abs_hil::BcuRestartSchedule faults(setup.restarts, setup.config.period_s);
    if (faults.any()) r.faults = &faults;
    r.dt_s = setup.config.period_s;
    r.dt = static_cast<float>(setup.config.period_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProg, e.what());
    return 2;
  }
  if (!abs_bcu_init(&r.bcu, &r.params)) {
    std::fprintf(stderr, "%s: the firmware refused the parameters (ABS_FAULT_CONFIG)\n", kProg);
  }
  r.start();

  // abs-bcu's run_loop, driven by the recorded frames instead of the bus
  r.prepare(0);
  bool started = false;
  int64_t s_last = 0;
  int32_t last_seq = -1;
  char line[256];
  unsigned long lineno = 0;
  while (std::fgets(line, sizeof line, stdin) != nullptr) {
    ++lineno;
    abs_can_frame_t f;
    if (!parse_frame(line, &f)) {
      line[std::strcspn(line, "\r\n")] = '\0';
      std::fprintf(stderr, "%s: stdin line %lu: not \"ID DLC HEX\" (at most 8 data bytes): %.40s\n", kProg, lineno,
                   line);
      return 2;
    }
    uint16_t seq;
    if (!r.handle(f, &seq)) {
      if (f.id == ABS_ID_HIL_TICK) std::printf("BAD\n");  // not a valid tick: the firmware refused it
      continue;
    }
    if (!started) {
      started = true;
      s_last = seq;
    } else {
      if (seq == static_cast<uint16_t>(last_seq)) {
        std::printf("REPEAT %u\n", static_cast<unsigned>(seq));
        continue;
      }
      const int64_t s = s_last + static_cast<int16_t>(static_cast<uint16_t>(seq - static_cast<uint16_t>(s_last)));
      if (s <= s_last) {
        std::printf("OLD %u\n", static_cast<unsigned>(seq));
        continue;
      }
      s_last = s;
    }
    r.step(seq);
    last_seq = seq;
    r.prepare(s_last + 1);
  }
  std::fflush(stdout);
  std::fprintf(stderr, "%s: %" PRIu32 " steps, %" PRIu32 " frames accepted, %" PRIu32 " refused, %" PRIu32
               " restarts (bcu_restart faults)\n", kProg, r.steps, r.bcu.cnt.frames_ok, r.task.rx_refused, r.restarts);
  return 0;
}
