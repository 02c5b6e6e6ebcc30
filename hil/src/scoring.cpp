#include "abs_hil/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "abs/bcu.h"
#include "abs_plant/oracle.hpp"

namespace abs_hil {

namespace {
constexpr double kOnsetWindow = 0.3;   // s, SPEC targets: "after the first 0.3 s of braking"
constexpr double kLockSlip = 0.9;
constexpr double kLockSpeed = 5.0;     // m/s
constexpr unsigned kModeAntiskid = 1;  // ABS_WHEEL_ANTISKID
constexpr double kOverPeak = 0.03;     // slip more than 0.03 above the surface's peak slip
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

StopReferences stop_references(const abs_hil::Scenario& sc) {
  return StopReferences{abs_plant::oracle_distance(sc), abs_plant::actuator_bound_distance(sc)};
}

Scorer::Scorer(const abs_hil::Scenario& sc, const std::string& algorithm, double lambda_d, double lambda_p,
               StopReferences refs)
    : sc_(sc), dt_(sc.simulation.bcu_period_s), n_(sc.aircraft.n_wheels) {
  r_.scenario = sc.name;
  r_.algorithm = algorithm;
  r_.lambda_d = lambda_d;
  r_.lambda_p = lambda_p;
  r_.oracle_distance_m = std::isnan(refs.oracle_m) ? abs_plant::oracle_distance(sc) : refs.oracle_m;
  r_.actuator_bound_distance_m =
      std::isnan(refs.actuator_bound_m) ? abs_plant::actuator_bound_distance(sc) : refs.actuator_bound_m;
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
  const bool caution = (status_word & ABS_STATUS_CAUTION) != 0u;
  if (caution && !caution_prev_) {
    ++r_.caution_rises;
    if (std::isnan(r_.caution_first_s)) r_.caution_first_s = st.t;
  }
  caution_prev_ = caution;
  if ((status_word & ABS_STATUS_MANUAL) != 0u && std::isnan(r_.manual_first_s)) r_.manual_first_s = st.t;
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
  r_.actuator_bound_ratio = r_.actuator_bound_distance_m > 0 ? r_.distance_m / r_.actuator_bound_distance_m : 0.0;
  r_.slip_rms_error = sq_time_ > 0 ? std::sqrt(sq_ / sq_time_) : 0.0;  // NaN (null) in auto mode
  if (r_.lambda_mode == "auto") r_.max_overshoot = std::nan("");
  r_.slip_efficiency = mu_peak_int_ > 0 ? mu_int_ / mu_peak_int_ : 0.0;
  double duration = static_cast<double>(r_.periods) * dt_;
  r_.trigger_ratio = r_.periods ? static_cast<double>(r_.command_frames) / static_cast<double>(r_.periods) : 0.0;
  r_.chattering = duration > 0 ? tv_ / duration / n_ : 0.0;
  r_.bus_load = duration > 0 ? bits_ / (duration * 1.0e6) : 0.0;
  return r_;
}

Json record_json(const RunRecord& r) {
  Json o;
  o["scenario"] = r.scenario;
  o["algorithm"] = r.algorithm;
  o["stopped"] = r.stopped;
  o["distance_m"] = json_number(r.distance_m);
  o["stop_time_s"] = json_number(r.stop_time_s);
  o["oracle_distance_m"] = json_number(r.oracle_distance_m);
  o["oracle_ratio"] = json_number(r.oracle_ratio);
  o["actuator_bound_distance_m"] = json_number(r.actuator_bound_distance_m);
  o["actuator_bound_ratio"] = json_number(r.actuator_bound_ratio);
  o["lambda_mode"] = r.lambda_mode;
  o["lambda_d"] = json_number(r.lambda_d);
  o["lambda_p"] = json_number(r.lambda_p);
  o["max_slip"] = json_number(r.max_slip);
  o["max_slip_after_onset"] = json_number(r.max_slip_after_onset);
  o["max_overshoot"] = json_number(r.max_overshoot);
  o["slip_rms_error"] = json_number(r.slip_rms_error);
  o["slip_efficiency"] = json_number(r.slip_efficiency);
  o["trigger_ratio"] = json_number(r.trigger_ratio);
  o["chattering"] = json_number(r.chattering);
  o["bus_load"] = json_number(r.bus_load);
  o["locked_wheel_s"] = json_number(r.locked_wheel_s);
  o["max_time_over_peak_s"] = json_number(r.max_time_over_peak_s);
  o["antiskid_time_s"] = json_number(r.antiskid_time_s);
  o["release_time_s"] = json_number(r.release_time_s);
  o["reference_escalated_s"] = json_number(r.reference_escalated_s);
  o["caution_first_s"] = json_number(r.caution_first_s);
  o["caution_rises"] = r.caution_rises;
  o["manual_first_s"] = json_number(r.manual_first_s);
  o["pilot_reacted_s"] = json_number(r.pilot_reacted_s);
  o["periods"] = r.periods;
  o["command_frames"] = r.command_frames;
  o["transport"] = r.transport;
  o["mode"] = r.mode;
  if (r.deadline_misses >= 0) {
    o["deadline_misses"] = r.deadline_misses;
    o["latency_p50_us"] = json_number(r.latency_p50_us);
    o["latency_p99_us"] = json_number(r.latency_p99_us);
    o["latency_max_us"] = json_number(r.latency_max_us);
  }
  if (r.has_timing) o["timing"] = timing_json(r.timing);
  return o;
}

std::string to_json(const RunRecord& r) { return json_text(record_json(r)); }

std::string summary(const RunRecord& r) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%-12s %-6s %s  distance %.1f m (oracle %.1f m, ratio %.4f; actuator bound %.1f m, ratio %.4f)"
                "  time %.2f s\n"
                "  max slip %.4f (after 0.3 s %.4f, lambda_p %.3f: %s)  slip RMS err %.4f  efficiency %.3f\n"
                "  trigger ratio %.3f  chattering %.1f rad/s^2  bus load %.1f %%  locked %.3f s  [%s/%s]\n",
                r.scenario.c_str(), r.algorithm.c_str(), r.stopped ? "stopped" : "NOT STOPPED",
                r.distance_m, r.oracle_distance_m, r.oracle_ratio, r.actuator_bound_distance_m,
                r.actuator_bound_ratio, r.stop_time_s, r.max_slip,
                r.max_slip_after_onset, r.lambda_p,
                r.lambda_mode == "auto" ? "auto" : (r.max_slip_after_onset < r.lambda_p ? "kept" : "EXCEEDED"),
                r.slip_rms_error, r.slip_efficiency, r.trigger_ratio, r.chattering, 100.0 * r.bus_load,
                r.locked_wheel_s, r.transport.c_str(), r.mode.c_str());
  return r.has_timing ? buf + verdict_line(r.timing) : std::string(buf);
}

}  // namespace abs_hil
