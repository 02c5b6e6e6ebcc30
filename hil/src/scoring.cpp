#include "abs_hil/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "abs/bcu.h"
#include "abs_plant/oracle.hpp"

namespace abs_hil {

namespace {
constexpr double kOnsetWindow = 0.3;   // s, SPEC targets: "after the first 0.3 s of braking"
constexpr double kLockSlip = 0.9;
constexpr double kLockSpeed = 5.0;     // m/s
constexpr unsigned kModeAntiskid = 1;  // ABS_WHEEL_ANTISKID
constexpr double kOverPeak = 0.03;     // issue 8: slip more than 0.03 above the surface's peak slip
}  // namespace

void ReleaseTracker::sample(double t, double demand, double max_p) {
  if (open_) {
    Release& r = releases_.back();
    if (max_p < kReleasedPressurePa) {
      r.duration_s = t - r.t_s;
      r.completed = true;
      open_ = false;
    } else if (demand > kMinDemandPa) {
      r.duration_s = t - r.t_s;
      r.reapplied = true;
      open_ = false;
    }
  }
  if (demand > kMinDemandPa) {
    armed_ = true;
  } else if (demand <= 0.0 && armed_) {
    armed_ = false;
    Release r;
    r.t_s = t;
    if (max_p < kReleasedPressurePa) r.completed = true;
    else open_ = true;
    releases_.push_back(r);
  }
}

void ReleaseTracker::finish(double t_end) {
  if (!open_) return;
  releases_.back().duration_s = std::max(0.0, t_end - releases_.back().t_s);
  open_ = false;
}

double ReleaseTracker::longest_s() const {
  if (releases_.empty()) return std::numeric_limits<double>::quiet_NaN();
  double m = 0.0;
  for (const Release& r : releases_) m = std::max(m, r.duration_s);
  return m;
}

Scorer::Scorer(const abs_hil::Scenario& sc, const std::string& algorithm, double lambda_d, double lambda_p)
    : sc_(sc), dt_(sc.simulation.bcu_period_s), n_(sc.aircraft.n_wheels) {
  r_.scenario = sc.name;
  r_.algorithm = algorithm;
  r_.lambda_d = lambda_d;
  r_.lambda_p = lambda_p;
  r_.oracle_distance_m = abs_plant::oracle_distance(sc);
  for (const auto& seg : sc.runway) {
    const abs_plant::TyrePeak pk = seg.tyre.peak();
    mu_peak_.push_back(pk.mu_peak);
    lambda_peak_.push_back(pk.lambda_peak);
  }
  if (std::isnan(lambda_d)) r_.lambda_mode = "auto";
}

void Scorer::sample(const abs_plant::PlantState& st, const double* held, uint16_t modes,
                    unsigned bus_bits, unsigned cmd_frames, uint16_t status_word) {
  r_.periods++;
  if ((status_word & ABS_STATUS_REF_ESCALATED) != 0u && std::isnan(r_.reference_escalated_s))
    r_.reference_escalated_s = st.t;
  r_.command_frames += cmd_frames;
  bits_ += bus_bits;
  const int seg = std::min(std::max(st.segment, 0), static_cast<int>(mu_peak_.size()) - 1);
  const abs_plant::TyreModel& tyre = sc_.runway[static_cast<size_t>(seg)].tyre;
  const double mu_peak = mu_peak_[static_cast<size_t>(seg)];
  bool any_locked = false;
  bool any_active = false;
  bool over_peak = false;
  const double peak_slip = lambda_peak_[static_cast<size_t>(seg)];
  for (int w = 0; w < n_; ++w) {
    const auto& ws = st.wheel[w];
    if (ws.slip > kLockSlip) any_locked = true;
    bool active = ((modes >> (2 * w)) & 3u) == kModeAntiskid;
    if (!active) continue;
    any_active = true;
    if (ws.slip > peak_slip + kOverPeak) over_peak = true;
    r_.max_slip = std::max(r_.max_slip, ws.slip);
    if (r_.lambda_mode == "fixed") r_.max_overshoot = std::max(r_.max_overshoot, ws.slip - r_.lambda_d);
    if (st.t >= kOnsetWindow) {
      r_.max_slip_after_onset = std::max(r_.max_slip_after_onset, ws.slip);
      double e = ws.slip - r_.lambda_d;
      sq_ += e * e * dt_;
      sq_time_ += dt_;
    }
    mu_int_ += tyre.mu(ws.slip) * dt_;
    mu_peak_int_ += mu_peak * dt_;
  }
  if (any_active) r_.antiskid_time_s += dt_;
  over_peak_run_ = over_peak ? over_peak_run_ + dt_ : 0.0;
  r_.max_time_over_peak_s = std::max(r_.max_time_over_peak_s, over_peak_run_);
  if (any_locked && st.V > kLockSpeed) r_.locked_wheel_s += dt_;
  double max_p = 0.0;
  for (int w = 0; w < n_; ++w) max_p = std::max(max_p, st.wheel[w].P);
  releases_.sample(st.t, st.demand_pa, max_p);
  if (have_prev_) {
    for (int w = 0; w < n_; ++w) tv_ += std::fabs(held[w] - prev_cmd_[w]);
  }
  for (int w = 0; w < n_; ++w) prev_cmd_[w] = held[w];
  have_prev_ = true;
}

RunRecord Scorer::finish(const abs_plant::PlantState& st, bool stopped) {
  releases_.finish(st.t);
  r_.release_time_s = releases_.longest_s();
  r_.stopped = stopped;
  r_.distance_m = st.s;
  r_.stop_time_s = st.t;
  r_.oracle_ratio = r_.oracle_distance_m > 0 ? r_.distance_m / r_.oracle_distance_m : 0.0;
  r_.slip_rms_error = sq_time_ > 0 ? std::sqrt(sq_ / sq_time_) : 0.0;  // NaN (null) in auto mode
  if (r_.lambda_mode == "auto") r_.max_overshoot = std::nan("");
  r_.slip_efficiency = mu_peak_int_ > 0 ? mu_int_ / mu_peak_int_ : 0.0;
  double duration = static_cast<double>(r_.periods) * dt_;
  r_.trigger_ratio = r_.periods ? static_cast<double>(r_.command_frames) / static_cast<double>(r_.periods) : 0.0;
  r_.chattering = duration > 0 ? tv_ / duration / n_ : 0.0;
  r_.bus_load = duration > 0 ? bits_ / (duration * 1.0e6) : 0.0;
  return r_;
}

namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string str(const std::string& s) { return json_string(s); }
}  // namespace

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') { o += '\\'; o += c; }
    else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); o += b; }
    else o += c;
  }
  return o + "\"";
}

std::string to_json(const RunRecord& r) {
  std::ostringstream o;
  o << "{\n"
    << "  \"scenario\": " << str(r.scenario) << ",\n"
    << "  \"algorithm\": " << str(r.algorithm) << ",\n"
    << "  \"stopped\": " << (r.stopped ? "true" : "false") << ",\n"
    << "  \"distance_m\": " << num(r.distance_m) << ",\n"
    << "  \"stop_time_s\": " << num(r.stop_time_s) << ",\n"
    << "  \"oracle_distance_m\": " << num(r.oracle_distance_m) << ",\n"
    << "  \"oracle_ratio\": " << num(r.oracle_ratio) << ",\n"
    << "  \"lambda_mode\": " << str(r.lambda_mode) << ",\n"
    << "  \"lambda_d\": " << num(r.lambda_d) << ",\n"
    << "  \"lambda_p\": " << num(r.lambda_p) << ",\n"
    << "  \"max_slip\": " << num(r.max_slip) << ",\n"
    << "  \"max_slip_after_onset\": " << num(r.max_slip_after_onset) << ",\n"
    << "  \"max_overshoot\": " << num(r.max_overshoot) << ",\n"
    << "  \"slip_rms_error\": " << num(r.slip_rms_error) << ",\n"
    << "  \"slip_efficiency\": " << num(r.slip_efficiency) << ",\n"
    << "  \"trigger_ratio\": " << num(r.trigger_ratio) << ",\n"
    << "  \"chattering\": " << num(r.chattering) << ",\n"
    << "  \"bus_load\": " << num(r.bus_load) << ",\n"
    << "  \"locked_wheel_s\": " << num(r.locked_wheel_s) << ",\n"
    << "  \"max_time_over_peak_s\": " << num(r.max_time_over_peak_s) << ",\n"
    << "  \"antiskid_time_s\": " << num(r.antiskid_time_s) << ",\n"
    << "  \"release_time_s\": " << num(r.release_time_s) << ",\n"
    << "  \"reference_escalated_s\": " << num(r.reference_escalated_s) << ",\n"
    << "  \"periods\": " << r.periods << ",\n"
    << "  \"command_frames\": " << r.command_frames << ",\n"
    << "  \"transport\": " << str(r.transport) << ",\n"
    << "  \"mode\": " << str(r.mode);
  if (r.deadline_misses >= 0) {
    o << ",\n  \"deadline_misses\": " << r.deadline_misses
      << ",\n  \"latency_p50_us\": " << num(r.latency_p50_us)
      << ",\n  \"latency_p99_us\": " << num(r.latency_p99_us)
      << ",\n  \"latency_max_us\": " << num(r.latency_max_us);
  }
  if (r.has_timing) o << ",\n  \"timing\": " << timing_json(r.timing, "  ");
  o << "\n}\n";
  return o.str();
}

std::string summary(const RunRecord& r) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%-12s %-6s %s  distance %.1f m (oracle %.1f m, ratio %.4f)  time %.2f s\n"
                "  max slip %.4f (after 0.3 s %.4f, lambda_p %.3f: %s)  slip RMS err %.4f  efficiency %.3f\n"
                "  trigger ratio %.3f  chattering %.1f rad/s^2  bus load %.1f %%  locked %.3f s  [%s/%s]\n",
                r.scenario.c_str(), r.algorithm.c_str(), r.stopped ? "stopped" : "NOT STOPPED",
                r.distance_m, r.oracle_distance_m, r.oracle_ratio, r.stop_time_s, r.max_slip,
                r.max_slip_after_onset, r.lambda_p,
                r.lambda_mode == "auto" ? "auto" : (r.max_slip_after_onset < r.lambda_p ? "kept" : "EXCEEDED"),
                r.slip_rms_error, r.slip_efficiency, r.trigger_ratio, r.chattering, 100.0 * r.bus_load,
                r.locked_wheel_s, r.transport.c_str(), r.mode.c_str());
  return r.has_timing ? buf + verdict_line(r.timing) : std::string(buf);
}

}  // namespace abs_hil
