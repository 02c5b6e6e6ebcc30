#include "abs_hil/rt_timing.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace abs_hil {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = idx - static_cast<double>(lo);
  return v[lo] * (1.0 - f) + v[hi] * f;
}

void judge(RtTiming& t) {
  const RtLimits& l = t.limits;
  if (t.free_running) t.late_answers = t.stale_commands;
  t.deadline_misses = t.plant_stalls + t.late_answers + t.bcu_timer_steps;
  const double n = t.periods > 0 ? static_cast<double>(t.periods) : 1.0;
  t.miss_fraction = static_cast<double>(t.deadline_misses) / n;
  const double late_fraction = static_cast<double>(t.late_answers) / n;
  const double sim_ms = n * t.period_us / 1000.0;
  const double paused_fraction = t.paused_ms / sim_ms;
  t.reasons.clear();
  char b[200];
  auto over = [&](bool bad, const char* fmt, double v, double lim) {
    if (!bad) return;
    std::snprintf(b, sizeof b, fmt, v, lim);
    t.reasons.push_back(b);
  };
  over(t.periods == 0, "no period ran (%.0f of %.0f)", 0.0, 0.0);
  over(t.miss_fraction > l.max_miss_fraction, "deadline misses %.2f %% (limit %.2f %%)", 100.0 * t.miss_fraction,
       100.0 * l.max_miss_fraction);
  over(late_fraction > l.max_late_answer_fraction, "late answers %.2f %% (limit %.2f %%)", 100.0 * late_fraction,
       100.0 * l.max_late_answer_fraction);
  over(t.longest_late_run > l.max_late_run, "%.0f late answers in a row (limit %.0f)",
       static_cast<double>(t.longest_late_run), static_cast<double>(l.max_late_run));
  over(t.longest_stall_ms > l.max_stall_ms, "a plant stall of %.1f ms (limit %.1f ms)", t.longest_stall_ms,
       l.max_stall_ms);
  over(paused_fraction > l.max_paused_fraction, "the plant paused %.2f %% of the run (limit %.2f %%)",
       100.0 * paused_fraction, 100.0 * l.max_paused_fraction);
  if (t.free_running) {
    const double lim = l.max_free_latency_p99_periods * t.period_us;
    over(t.latency_p99_us > lim, "sensor-to-command latency p99 %.0f us (limit %.0f us)", t.latency_p99_us, lim);
    over(t.latency_samples == 0 && t.periods > 0, "no BCU_CMD echoed a sensor frame (%.0f of %.0f)", 0.0, n);
    over(t.status_frames < 2 && t.periods > 0, "%.0f BCU_STATUS frames: the BCU's clock is not seen (limit %.0f)",
         static_cast<double>(t.status_frames), 2.0);
    over(t.bcu_silences > l.max_bcu_silences, "%.0f BCU_STATUS gaps over 3 intervals (limit %.0f)",
         static_cast<double>(t.bcu_silences), static_cast<double>(l.max_bcu_silences));
  } else {
    over(t.latency_p99_us > l.max_latency_p99_us, "latency p99 %.0f us (limit %.0f us)", t.latency_p99_us,
         l.max_latency_p99_us);
    over(t.latency_samples == 0 && t.periods > 0, "no answer measured (%.0f of %.0f)", 0.0, n);
  }
  over(t.bcu_timer_steps > l.max_bcu_timer_steps, "the BCU stepped %.0f periods without a tick (limit %.0f)",
       static_cast<double>(t.bcu_timer_steps), static_cast<double>(l.max_bcu_timer_steps));
  t.valid = t.reasons.empty();
}

std::string verdict_line(const RtTiming& t) {
  char b[512];
  std::snprintf(b, sizeof b,
                "misses %" PRIu64 " of %" PRIu64 " periods (%.2f %%: %" PRIu64 " plant stalls, longest %.1f ms, %" PRIu64
                " late answers, %" PRIu64 " BCU timer steps); latency p50 %.0f us p99 %.0f us; wake-up p99 %.0f us",
                t.deadline_misses, t.periods, 100.0 * t.miss_fraction, t.plant_stalls, t.longest_stall_ms,
                t.late_answers, t.bcu_timer_steps, t.latency_p50_us, t.latency_p99_us, t.wake_late_p99_us);
  std::string body = b;
  if (t.free_running) {
    std::snprintf(b, sizeof b,
                  "; free-running: %" PRIu64 " commands, age p50 %.0f p99 %.0f max %.0f periods, %" PRIu64
                  " stale; BCU_STATUS every %.1f ms (p99 %.1f, max %.1f), BCU period %.1f us, %" PRIu64 " silences",
                  t.cmd_samples, t.cmd_age_p50, t.cmd_age_p99, t.cmd_age_max, t.stale_commands,
                  t.status_interval_p50_ms, t.status_interval_p99_ms, t.status_interval_max_ms, t.bcu_period_est_us,
                  t.bcu_silences);
    body += b;
  }
  std::string s = t.valid ? "  timing: valid (" + body + ")\n"
                          : "  timing: DEGRADED - the run did not keep real time; do not use these numbers as a "
                            "clean result (" + body + ")\n";
  for (const std::string& r : t.reasons) s += "    - " + r + "\n";
  return s;
}

Json timing_json(const RtTiming& t) {
  const RtLimits& l = t.limits;
  Json o;
  o["verdict"] = t.valid ? "valid" : "degraded";
  o["reasons"] = t.reasons;
  o["periods"] = t.periods;
  o["deadline_misses"] = t.deadline_misses;
  o["miss_fraction"] = json_fixed(t.miss_fraction, 6);
  o["plant_stalls"] = t.plant_stalls;
  o["longest_stall_ms"] = json_fixed(t.longest_stall_ms, 3);
  o["paused_ms"] = json_fixed(t.paused_ms, 3);
  o["late_answers"] = t.late_answers;
  o["longest_late_run"] = t.longest_late_run;
  o["bcu_timer_steps"] = t.bcu_timer_steps;
  o["latency_p50_us"] = json_fixed(t.latency_p50_us, 2);
  o["latency_p99_us"] = json_fixed(t.latency_p99_us, 2);
  o["latency_max_us"] = json_fixed(t.latency_max_us, 2);
  o["wake_late_p50_us"] = json_fixed(t.wake_late_p50_us, 2);
  o["wake_late_p99_us"] = json_fixed(t.wake_late_p99_us, 2);
  o["wake_late_max_us"] = json_fixed(t.wake_late_max_us, 2);
  Json lim;  // the old "%g": six significant digits
  lim["max_miss_fraction"] = json_number(l.max_miss_fraction, 6);
  lim["max_late_answer_fraction"] = json_number(l.max_late_answer_fraction, 6);
  lim["max_late_run"] = l.max_late_run;
  lim["max_stall_ms"] = json_number(l.max_stall_ms, 6);
  lim["max_paused_fraction"] = json_number(l.max_paused_fraction, 6);
  lim["max_latency_p99_us"] = json_number(l.max_latency_p99_us, 6);
  lim["max_bcu_timer_steps"] = l.max_bcu_timer_steps;
  o["limits"] = lim;
  if (t.free_running) {
    Json f;
    f["cmd_samples"] = t.cmd_samples;
    f["cmd_unmatched"] = t.cmd_unmatched;
    f["cmd_age_p50_periods"] = json_fixed(t.cmd_age_p50, 1);
    f["cmd_age_p99_periods"] = json_fixed(t.cmd_age_p99, 1);
    f["cmd_age_max_periods"] = json_fixed(t.cmd_age_max, 1);
    f["stale_commands"] = t.stale_commands;
    f["status_frames"] = t.status_frames;
    f["status_interval_p50_ms"] = json_fixed(t.status_interval_p50_ms, 3);
    f["status_interval_p99_ms"] = json_fixed(t.status_interval_p99_ms, 3);
    f["status_interval_max_ms"] = json_fixed(t.status_interval_max_ms, 3);
    f["bcu_period_est_us"] = json_fixed(t.bcu_period_est_us, 2);
    f["bcu_silences"] = t.bcu_silences;
    f["max_latency_p99_periods"] = json_number(l.max_free_latency_p99_periods, 6);
    o["free_running"] = f;
  }
  return o;
}

}  // namespace abs_hil
