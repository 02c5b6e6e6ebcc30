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
                          : "  timing: DEGRADED - the host did not keep real time; do not use these numbers as a "
                            "clean result (" + body + ")\n";
  for (const std::string& r : t.reasons) s += "    - " + r + "\n";
  return s;
}

std::string timing_json(const RtTiming& t, const std::string& in) {
  char b[2048];
  std::string reasons = "[";
  for (size_t i = 0; i < t.reasons.size(); ++i) {
    reasons += (i ? ", \"" : "\"") + t.reasons[i] + "\"";
  }
  reasons += "]";
  const RtLimits& l = t.limits;
  std::snprintf(
      b, sizeof b,
      "{\n%s  \"verdict\": \"%s\",\n%s  \"reasons\": %s,\n%s  \"periods\": %" PRIu64 ",\n"
      "%s  \"deadline_misses\": %" PRIu64 ",\n%s  \"miss_fraction\": %.6f,\n"
      "%s  \"plant_stalls\": %" PRIu64 ",\n%s  \"longest_stall_ms\": %.3f,\n%s  \"paused_ms\": %.3f,\n"
      "%s  \"late_answers\": %" PRIu64 ",\n%s  \"longest_late_run\": %" PRIu64 ",\n"
      "%s  \"bcu_timer_steps\": %" PRIu64 ",\n"
      "%s  \"latency_p50_us\": %.2f,\n%s  \"latency_p99_us\": %.2f,\n%s  \"latency_max_us\": %.2f,\n"
      "%s  \"wake_late_p50_us\": %.2f,\n%s  \"wake_late_p99_us\": %.2f,\n%s  \"wake_late_max_us\": %.2f,\n"
      "%s  \"limits\": {\"max_miss_fraction\": %g, \"max_late_answer_fraction\": %g, \"max_late_run\": %" PRIu64
      ", \"max_stall_ms\": %g, \"max_paused_fraction\": %g, \"max_latency_p99_us\": %g, "
      "\"max_bcu_timer_steps\": %" PRIu64 "}\n%s}",
      in.c_str(), t.valid ? "valid" : "degraded", in.c_str(), reasons.c_str(), in.c_str(), t.periods, in.c_str(),
      t.deadline_misses, in.c_str(), t.miss_fraction, in.c_str(), t.plant_stalls, in.c_str(), t.longest_stall_ms,
      in.c_str(), t.paused_ms, in.c_str(), t.late_answers, in.c_str(), t.longest_late_run, in.c_str(),
      t.bcu_timer_steps, in.c_str(), t.latency_p50_us, in.c_str(), t.latency_p99_us, in.c_str(), t.latency_max_us,
      in.c_str(), t.wake_late_p50_us, in.c_str(), t.wake_late_p99_us, in.c_str(), t.wake_late_max_us, in.c_str(),
      l.max_miss_fraction, l.max_late_answer_fraction, l.max_late_run, l.max_stall_ms, l.max_paused_fraction,
      l.max_latency_p99_us, l.max_bcu_timer_steps, in.c_str());
  std::string out = b;
  if (t.free_running) {
    char f[1024];
    std::snprintf(f, sizeof f,
                  ",\n%s  \"free_running\": {\"cmd_samples\": %" PRIu64 ", \"cmd_unmatched\": %" PRIu64
                  ", \"cmd_age_p50_periods\": %.1f, \"cmd_age_p99_periods\": %.1f, \"cmd_age_max_periods\": %.1f"
                  ", \"stale_commands\": %" PRIu64 ", \"status_frames\": %" PRIu64
                  ", \"status_interval_p50_ms\": %.3f, \"status_interval_p99_ms\": %.3f"
                  ", \"status_interval_max_ms\": %.3f, \"bcu_period_est_us\": %.2f, \"bcu_silences\": %" PRIu64
                  ", \"max_latency_p99_periods\": %g}\n%s}",
                  in.c_str(), t.cmd_samples, t.cmd_unmatched, t.cmd_age_p50, t.cmd_age_p99, t.cmd_age_max,
                  t.stale_commands, t.status_frames, t.status_interval_p50_ms, t.status_interval_p99_ms,
                  t.status_interval_max_ms, t.bcu_period_est_us, t.bcu_silences, l.max_free_latency_p99_periods,
                  in.c_str());
    out = out.substr(0, out.size() - (in.size() + 2)) + f;  // before the closing "\n<in>}"
  }
  return out;
}

}  // namespace abs_hil
