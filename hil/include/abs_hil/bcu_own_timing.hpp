// What the BCU itself controls in a real-time run, measured inside abs-bcu and
// judged by abs-hil on every real-time attempt, whatever the host did
// (docs/hil.md "The BCU's own figures"):
//   cost    the thread CPU time the BCU process spent per period (its drain,
//           step, transmission and telemetry); CPU time does not grow when the
//           host is slow to wake the process or preempts it
//   answer  from the moment the BCU began a period's work (its wake-up, or the
//           end of the previous period's work when ticks queued behind a
//           stall) to the period's answer handed to the transport
//   unanswered  periods the BCU stepped on a tick whose answer (its command
//           frames and HIL_ACK, or the frames of a free-running period) did
//           not all reach the transport
// The host's lateness (how late it woke the BCU) is the timing verdict's
// (rt_timing.hpp); these figures are the BCU's alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "abs_hil/json.hpp"

namespace abs_hil {

// The answer time is judged at its median: it is wall time, so a host that stalls the
// BCU in one period in a hundred moves its p99 (printed, not judged), while its median
// moves only when the host stalls it in every other period.
struct BcuOwnLimits {
  double max_cost_p99_us = 400.0;    // CPU time: 40 % of the 1 ms period (docs/hil.md: 118-231 us measured)
  double max_answer_p50_us = 400.0;  // wall time: the plant takes commands until 750 us after the tick
  uint64_t max_unanswered = 0;       // a BCU answers every period it steps
};

struct BcuOwnTiming {
  uint64_t periods = 0;     // periods stepped on a tick (free-running: on the BCU's timer)
  uint64_t unanswered = 0;
  double cost_p50_us = -1.0, cost_p99_us = -1.0, cost_max_us = -1.0;
  double answer_p50_us = -1.0, answer_p99_us = -1.0, answer_max_us = -1.0;
  double burn_us = 0.0;     // test hook --test-burn-us (0: off)
  uint64_t drop_every = 0;  // test hook --test-drop-every (0: off)
  BcuOwnLimits limits;
  bool valid = false;
  std::vector<std::string> reasons;
};

// Samples of one run, kept in memory reserved before the run starts.
class BcuOwnSamples {
 public:
  explicit BcuOwnSamples(size_t reserve_periods);
  // one period: its cost and answer time in nanoseconds, and whether it was answered
  void add(int64_t cost_ns, int64_t answer_ns, bool answered);
  BcuOwnTiming summary() const;

 private:
  std::vector<float> cost_us_, answer_us_;
  uint64_t periods_ = 0, unanswered_ = 0;
};

// Sets valid and reasons from the figures and the limits.
void judge_bcu_own(BcuOwnTiming& t);

// The "bcu_own" object (of bcu_own.json, and of the record's timing).
Json bcu_own_json(const BcuOwnTiming& t);

// Reads what bcu_own_json wrote; false with a message when a field is missing or of the wrong type.
bool bcu_own_from_json(const Json& j, BcuOwnTiming* t, std::string* err);

// One line and the reasons: "  BCU's own figures: valid (...)" or "... FAILED (...)".
std::string bcu_own_line(const BcuOwnTiming& t);

}  // namespace abs_hil
