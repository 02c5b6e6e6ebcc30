// How well a real-time HIL run kept time, and whether its record can be
// trusted (docs/hil.md "Timing verdict"). abs-plant fills RtTiming from what it
// measured, judge() compares it with stated limits and says `valid` or
// `degraded` with the reasons; the record, the summary and timing.json carry it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "abs_hil/json.hpp"

namespace abs_hil {

// The limits a real-time run must keep for its physics to equal a rig's.
// Their reasons are in docs/hil.md; every one is printed with the verdict.
struct RtLimits {
  double max_miss_fraction = 0.01;      // all deadline misses / periods
  double max_late_answer_fraction = 0.005;  // periods whose commands applied one period late
  uint64_t max_late_run = 4;            // consecutive late answers (the BCU's 5-period time-outs)
  double max_stall_ms = 50.0;           // longest plant stall (the world paused)
  double max_paused_fraction = 0.01;    // time the world paused / simulated time
  double max_latency_p99_us = 500.0;    // tick sent -> ack received, 99th percentile
  uint64_t max_bcu_timer_steps = 0;     // BCU periods stepped without a tick (the plant was lost)
  // free-running (a BCU without harness frames): judged from its frames alone
  double max_free_latency_p99_periods = 2.0;  // sensor frame sent -> command echoing it, in periods
  uint64_t max_bcu_silences = 0;        // BCU_STATUS gaps longer than 3 status intervals
};

struct RtTiming {
  uint64_t periods = 0;
  double period_us = 1000.0;
  // plant wake-ups more than T/2 late: the plant re-bases its clock (the
  // world pauses for the stall instead of running unanswered periods in a burst)
  uint64_t plant_stalls = 0;
  double longest_stall_ms = 0.0;
  double paused_ms = 0.0;
  // answers that came after the guard: those commands applied one period late
  uint64_t late_answers = 0;
  uint64_t longest_late_run = 0;
  uint64_t bcu_timer_steps = 0;  // the BCU's own count (HIL_ACK): periods it stepped on its timer
  uint64_t deadline_misses = 0;  // plant_stalls + late_answers + bcu_timer_steps
  double miss_fraction = 0.0;
  double latency_p50_us = -1.0, latency_p99_us = -1.0, latency_max_us = -1.0;
  double wake_late_p50_us = -1.0, wake_late_p99_us = -1.0, wake_late_max_us = -1.0;
  size_t latency_samples = 0;
  double wall_s = 0.0;
  // Free-running mode (abs-plant --free-running): no HIL_TICK/HIL_ACK. The
  // latency above is then sensor frame sent -> BCU_CMD whose Echo names it
  // arrived; a command is stale when it answers a sensor frame two or more
  // plant periods old (it counts as a late answer); the BCU's own clock is
  // seen through the 10-period cadence of BCU_STATUS.
  bool free_running = false;
  uint64_t cmd_samples = 0;          // BCU_CMD frames with a valid CRC whose Echo matched a sent period
  uint64_t cmd_unmatched = 0;        // valid BCU_CMD whose Echo matched no recent period
  double cmd_age_p50 = -1.0, cmd_age_p99 = -1.0, cmd_age_max = -1.0;  // periods, at arrival
  uint64_t stale_commands = 0;       // age >= 2 periods
  uint64_t status_frames = 0;
  double status_interval_p50_ms = -1.0, status_interval_p99_ms = -1.0, status_interval_max_ms = -1.0;
  double bcu_period_est_us = -1.0;   // mean BCU_STATUS interval / the BCU's status_every_periods
  uint64_t bcu_silences = 0;         // BCU_STATUS gaps > 3 nominal intervals
  RtLimits limits;
  bool valid = false;
  std::vector<std::string> reasons;  // why degraded (empty when valid)
};

// Sets deadline_misses, miss_fraction, valid and reasons from the counts.
void judge(RtTiming& t);

// One line: "timing: valid (...)" or "timing: DEGRADED: reason; reason".
std::string verdict_line(const RtTiming& t);

// The "timing" object of the record and of timing.json.
Json timing_json(const RtTiming& t);

// Percentile p (0..1) of v, linear between ranks; -1 for an empty vector.
double percentile(std::vector<double> v, double p);

}  // namespace abs_hil
