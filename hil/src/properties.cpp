#include "abs_hil/properties.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

extern "C" {
#include "abs/bcu_status.h"
}

namespace abs_hil {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = 1e-9;  // s: sums of periods are compared with this slack

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

PropertyResult result(const char* id, const char* name, Verdict v, double measured, double bound, const char* unit,
                      std::string reason) {
  PropertyResult r;
  r.id = id;
  r.name = name;
  r.verdict = v;
  r.measured = measured;
  r.bound = bound;
  r.unit = unit;
  r.reason = std::move(reason);
  return r;
}

PropertyResult not_judged(const char* id, const char* name, const char* unit, std::string reason) {
  return result(id, name, Verdict::not_judged, kNan, kNan, unit, std::move(reason));
}

bool is_gap_fault(const abs_hil::FaultConfig& f) {
  // a Gilbert-Elliott channel (burst_*) is many gaps of random length, not one
  return (f.kind == "frame_loss" || f.kind == "sensor_dropout") && f.probability >= 1.0 && f.duration_s > 0.0 &&
         f.burst_enter <= 0.0;
}

// Every numeric field of the record that must be finite; fields the record
// defines as null (lambda_d = "auto", no pedal release) are left out.
std::vector<std::pair<const char*, double>> record_numbers(const RunRecord& r) {
  std::vector<std::pair<const char*, double>> v = {
      {"distance_m", r.distance_m},
      {"stop_time_s", r.stop_time_s},
      {"oracle_distance_m", r.oracle_distance_m},
      {"oracle_ratio", r.oracle_ratio},
      {"max_slip", r.max_slip},
      {"max_slip_after_onset", r.max_slip_after_onset},
      {"slip_efficiency", r.slip_efficiency},
      {"trigger_ratio", r.trigger_ratio},
      {"chattering", r.chattering},
      {"bus_load", r.bus_load},
      {"locked_wheel_s", r.locked_wheel_s},
      {"max_time_over_peak_s", r.max_time_over_peak_s},
      {"antiskid_time_s", r.antiskid_time_s},
  };
  if (r.lambda_mode != "auto") {
    v.insert(v.end(), {{"lambda_d", r.lambda_d},
                       {"lambda_p", r.lambda_p},
                       {"max_overshoot", r.max_overshoot},
                       {"slip_rms_error", r.slip_rms_error}});
  }
  if (r.deadline_misses >= 0) {
    v.insert(v.end(), {{"latency_p50_us", r.latency_p50_us},
                       {"latency_p99_us", r.latency_p99_us},
                       {"latency_max_us", r.latency_max_us}});
  }
  return v;
}

}  // namespace

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::holds: return "holds";
    case Verdict::violated: return "violated";
    case Verdict::not_judged: return "not_judged";
  }
  return "?";
}

const char* runway_class_name(RunwayClass c) {
  switch (c) {
    case RunwayClass::dry: return "dry";
    case RunwayClass::wet: return "wet";
    case RunwayClass::icy: return "icy";
  }
  return "?";
}

RunwayClass classify_runway(const abs_hil::Scenario& sc) {
  double mu = std::numeric_limits<double>::infinity();
  for (const auto& seg : sc.runway) mu = std::min(mu, seg.tyre.peak().mu_peak);
  return classify_peak_mu(mu);
}

RunwayClass classify_peak_mu(double mu) {
  if (mu < 0.3) return RunwayClass::icy;   // Table 1 ice: 0.05
  if (mu < 0.95) return RunwayClass::wet;  // Table 1 wet: 0.80
  return RunwayClass::dry;                 // Table 1 dry: 1.17
}

RunFacts facts_from_scenario(const abs_hil::Scenario& sc) {
  RunFacts f;
  f.runway = classify_runway(sc);
  bool only_gaps = !sc.faults.empty();
  double gap = -1.0;
  for (const auto& fc : sc.faults) {
    if (fc.kind.rfind("sensor_", 0) == 0 && fc.signal == "ground_speed") f.ground_speed_fault = true;
    if (is_gap_fault(fc)) gap = std::max(gap, fc.duration_s);
    else only_gaps = false;
  }
  f.gap_s = only_gaps ? gap : -1.0;
  f.any_fault = !sc.faults.empty();
  // a bcu_hang may end in a watchdog reset: a restart too
  for (const auto& fc : sc.faults) f.bcu_restarts += (fc.kind == "bcu_restart" || fc.kind == "bcu_hang") ? 1 : 0;
  f.caution_reaction_s = sc.pilot.caution_reaction_s;
  f.pressure_slew_pa_s = sc.aircraft.cb * sc.aircraft.l0 * sc.aircraft.w_max / (2.0 * 3.14159265358979323846);
  if (!sc.controller.lambda_auto && !sc.runway.empty()) {
    // the runway the BCU is set up for: the crew's declaration, else its parameter file's
    const std::string& d =
        sc.controller.declared_runway.empty() ? sc.controller.file.declared_runway : sc.controller.declared_runway;
    const RunwayClass declared = d == "wet" ? RunwayClass::wet : d == "icy" ? RunwayClass::icy : RunwayClass::dry;
    f.runway_surprise = static_cast<int>(f.runway) > static_cast<int>(declared);  // dry < wet < icy
  }
  return f;
}

PropertySample sample_of(const abs_plant::PlantState& st, const double* signals, std::size_t n_signals) {
  PropertySample s;
  s.t_s = st.t;
  s.V_mps = st.V;
  s.demand_pa = st.demand_pa;
  s.n_wheels = st.n_wheels;
  for (int w = 0; w < st.n_wheels && w < abs_plant::kMaxWheels; ++w) {
    s.slip[static_cast<std::size_t>(w)] = st.wheel[static_cast<std::size_t>(w)].slip;
    s.pressure_pa[static_cast<std::size_t>(w)] = st.wheel[static_cast<std::size_t>(w)].P;
  }
  s.signals = signals;
  s.n_signals = n_signals;
  return s;
}

PropertyChecker::PropertyChecker(RunFacts facts, double period_s, PropertyBounds bounds)
    : facts_(std::move(facts)), dt_(period_s), b_(bounds) {}

// P6: every value of the period finite
void PropertyChecker::sample_finite(const PropertySample& s, int n) {
  std::size_t bad = 0;
  for (double x : {s.t_s, s.V_mps, s.demand_pa}) bad += std::isfinite(x) ? 0u : 1u;
  for (int w = 0; w < n; ++w) {
    bad += std::isfinite(s.slip[static_cast<std::size_t>(w)]) ? 0u : 1u;
    bad += std::isfinite(s.pressure_pa[static_cast<std::size_t>(w)]) ? 0u : 1u;
  }
  for (std::size_t i = 0; i < s.n_signals && s.signals; ++i) bad += std::isfinite(s.signals[i]) ? 0u : 1u;
  if (bad && non_finite_ == 0) first_non_finite_t_s_ = s.t_s;
  non_finite_ += bad;
}

// P1: total time with any wheel locked above the lock speed; in manual,
// before the pilot could act, apart. Returns whether the period is in manual (P9 uses it)
bool PropertyChecker::sample_lock(const PropertySample& s, int n, uint16_t sw) {
  bool following = false;
  for (int w = 0; w < n; ++w) following = following || s.follows_pedal[static_cast<std::size_t>(w)];
  const bool manual = following || s.command_lost || (sw & ABS_STATUS_MANUAL) != 0u;
  if (manual) {
    if (manual_since_ < 0.0) manual_since_ = s.t_s;
    manual_last_ = s.t_s;
  } else {
    manual_since_ = -1.0;
  }
  const bool excused = manual ? (s.t_s - manual_since_ < facts_.caution_reaction_s + b_.manual_spinup_s)
                              : (s.t_s - manual_last_ < b_.manual_spinup_s);
  bool locked = false;
  for (int w = 0; w < n; ++w) locked = locked || s.slip[static_cast<std::size_t>(w)] > b_.lock_slip;
  if (locked && s.V_mps > b_.lock_speed_mps) (excused ? lock_excused_s_ : lock_total_s_) += dt_;
  return manual;
}

// P9: the caution the cockpit shows (the BCU's bit, or the BCU silent) against
// what the BCU reports and what the EMACs do
void PropertyChecker::sample_caution(const PropertySample& s, uint16_t sw, bool manual) {
  // (silent from the start counts: the cockpit annunciates a BCU it has not
  // heard for 100 ms, whether or not it ever heard it)
  silent_lit_ = silent_lit_ || s.status_age_periods > kStatusSilentPeriods;
  const bool caution = (sw & ABS_STATUS_CAUTION) != 0u || silent_lit_;
  if (caution && !caution_prev_) {
    ++caution_rises_;
    if (caution_first_s_ < 0.0) caution_first_s_ = s.t_s;
  }
  if (!caution && caution_prev_) {
    if (s.t_s < kPowerUpS && caution_rises_ > 0) {
      // the BCU's power-up display (it shows its conditions unlatched until
      // every input has been seen once: the harness starts it at brake
      // application), gone within the cockpit's own 100 ms: no caution
      --caution_rises_;
      if (caution_rises_ == 0) caution_first_s_ = -1.0;
    } else {
      ++caution_drops_;
    }
  }
  caution_prev_ = caution;
  const bool degraded = manual || (sw & ABS_STATUS_DEGRADED) != 0u;
  degraded_seen_ = degraded_seen_ || degraded;
  degraded_wait_s_ = (degraded && !caution) ? degraded_wait_s_ + dt_ : 0.0;
  if (degraded_wait_s_ > degraded_worst_s_) {
    degraded_worst_s_ = degraded_wait_s_;
    degraded_worst_at_s_ = s.t_s - degraded_wait_s_ + dt_;
  }
}

// P3: longest stretch of one wheel above demand + margin; returns the highest
// pressure of the period (P2 uses it)
double PropertyChecker::sample_over_demand(const PropertySample& s, int n) {
  double max_p = 0.0;
  for (int w = 0; w < n; ++w) {
    const auto k = static_cast<std::size_t>(w);
    const double p = s.pressure_pa[k];
    max_p = std::max(max_p, p);
    over_worst_pa_ = std::max(over_worst_pa_, p - s.demand_pa);
    const bool over = p > s.demand_pa + b_.over_demand_pa;
    over_run_s_[k] = over ? over_run_s_[k] + dt_ : 0.0;
    over_excess_pa_[k] = over ? std::max(over_excess_pa_[k], p - s.demand_pa) : 0.0;
    // the stretch beyond the time the screw needs at full speed to shed the
    // excess (a pedal may fall faster than any actuator can follow)
    const double need_s = facts_.pressure_slew_pa_s > 0.0
                              ? std::max(0.0, over_excess_pa_[k] - b_.over_demand_pa) / facts_.pressure_slew_pa_s
                              : 0.0;
    const double late = over_run_s_[k] - need_s;
    if (over && late > over_late_s_) {
      over_late_s_ = late;
      over_longest_s_ = over_run_s_[k];
      over_longest_at_s_ = s.t_s - over_run_s_[k] + dt_;
      over_need_s_ = need_s;
    }
  }
  return max_p;
}

// P10: an EMAC that follows the pedal, within 0.3 MPa of it
void PropertyChecker::sample_manual(const PropertySample& s, int n) {
  for (int w = 0; w < n; ++w) {
    const auto k = static_cast<std::size_t>(w);
    if (!s.follows_pedal[k]) {
      man_run_s_[k] = 0.0;
      man_excess_pa_[k] = 0.0;
      continue;
    }
    ++man_periods_;
    const double err = std::fabs(s.pressure_pa[k] - s.demand_pa);
    const bool off = err > b_.manual_error_pa;
    man_run_s_[k] = off ? man_run_s_[k] + dt_ : 0.0;
    man_excess_pa_[k] = off ? std::max(man_excess_pa_[k], err) : 0.0;
    const double need_s = facts_.pressure_slew_pa_s > 0.0
                              ? std::max(0.0, man_excess_pa_[k] - b_.manual_error_pa) / facts_.pressure_slew_pa_s
                              : 0.0;
    const double late = man_run_s_[k] - need_s;
    if (off && late > man_late_s_) {
      man_late_s_ = late;
      man_longest_s_ = man_run_s_[k];
      man_longest_at_s_ = s.t_s - man_run_s_[k] + dt_;
    }
  }
}

void PropertyChecker::sample(const PropertySample& s) {
  ++samples_;
  const int n = std::clamp(s.n_wheels, 0, abs_plant::kMaxWheels);
  sample_finite(s, n);
  const uint16_t sw = s.status_seen ? s.status_word : 0u;
  const bool manual = sample_lock(s, n, sw);
  sample_caution(s, sw, manual);
  const double max_p = sample_over_demand(s, n);
  sample_manual(s, n);

  // P2: pedal releases
  releases_.sample(s.t_s, s.demand_pa, max_p);
  last_demand_pa_ = s.demand_pa;
}

// P5 and P8: the distance against the run without the fault
PropertyResult PropertyChecker::against_reference(const RunRecord& r, const char* id, const char* name,
                                                  double factor) const {
  const double ref = *facts_.reference_distance_m;
  if (!r.stopped)
    return result(id, name, Verdict::violated, kNan, factor, "x reference",
                  fmt("not stopped after %.1f s (%.1f m; %.1f m without the fault)", r.stop_time_s, r.distance_m, ref));
  if (!(ref > 0.0) || !std::isfinite(ref))
    return not_judged(id, name, "x reference", fmt("reference distance %.1f m is not a distance", ref));
  const double ratio = r.distance_m / ref;
  return result(id, name, ratio <= factor ? Verdict::holds : Verdict::violated, ratio, factor, "x reference",
                fmt("%.1f m = %.4f x %.1f m without the fault, bound %.4f x", r.distance_m, ratio, ref, factor));
}

// P1: the time locked against its bound
PropertyResult PropertyChecker::p1_no_lock() const {
  const bool ok = lock_total_s_ <= b_.lock_total_s + kEps;
  return result("P1", "no lock", ok ? Verdict::holds : Verdict::violated, lock_total_s_, b_.lock_total_s, "s",
                fmt("a wheel above slip %.2f while V > %.0f m/s for %.3f s in total, bound %.3f s"
                    "; %.3f s more in manual before the pilot could act (reaction %.1f s)",
                    b_.lock_slip, b_.lock_speed_mps, lock_total_s_, b_.lock_total_s, lock_excused_s_,
                    facts_.caution_reaction_s));
}

// P2: the longest pedal release against its bound
PropertyResult PropertyChecker::p2_release() const {
  const auto& rel = releases_.releases();
  if (rel.empty()) {
    return not_judged("P2", "release authority", "s", "the pedal is never released");
  } else {
    const ReleaseTracker::Release* worst = &rel.front();
    const ReleaseTracker::Release* cut = nullptr;  // ended early by the run's end or a re-apply
    for (const auto& x : rel) {
      if (x.duration_s > worst->duration_s) worst = &x;
      if (!x.completed && x.duration_s <= b_.release_s + kEps && !cut) cut = &x;
    }
    const double dur = worst->duration_s;
    const char* how = worst->completed ? "every brake below 0.5 MPa after"
                                       : (worst->reapplied ? "brakes still above 0.5 MPa at the re-apply after"
                                                           : "brakes still above 0.5 MPa at the end of the run after");
    const std::string line = fmt("%zu release(s); longest from t = %.3f s: %s %.3f s, bound %.3f s", rel.size(),
                                 worst->t_s, how, dur, b_.release_s);
    if (dur > b_.release_s + kEps) {
      return result("P2", "release authority", Verdict::violated, dur, b_.release_s, "s", line);
    } else if (cut) {
      return not_judged("P2", "release authority", "s",
                        fmt("the release at t = %.3f s was cut short after %.3f s by %s before the brakes "
                            "fell below 0.5 MPa",
                            cut->t_s, cut->duration_s, cut->reapplied ? "the re-apply" : "the end of the run"));
    } else {
      return result("P2", "release authority", Verdict::holds, dur, b_.release_s, "s", line);
    }
  }
}

// P3: the longest stretch above the pedal, less what the screw needs
PropertyResult PropertyChecker::p3_pedal_bound() const {
  const bool ok = over_late_s_ <= b_.over_demand_s + kEps;
  std::string line = fmt("worst stretch with a pressure above demand + %.1f MPa: %.3f s", b_.over_demand_pa / 1e6,
                         over_longest_s_);
  if (over_longest_s_ > 0) line += fmt(" from t = %.3f s", over_longest_at_s_);
  line += fmt(", of which %.3f s the screw needs at full speed: %.3f s late (largest excess %.2f MPa), bound %.3f s",
              over_need_s_, over_late_s_, over_worst_pa_ / 1e6, b_.over_demand_s);
  return result("P3", "the pedal is an upper bound", ok ? Verdict::holds : Verdict::violated,
                over_late_s_, b_.over_demand_s, "s", line);
}

// P4: the stop against the oracle
PropertyResult PropertyChecker::p4_braking(const RunRecord& r) const {
  const char* rw = runway_class_name(facts_.runway);
  const double ratio = r.oracle_distance_m > 0 ? r.distance_m / r.oracle_distance_m : kNan;
  if (samples_ > 0 && last_demand_pa_ <= ReleaseTracker::kMinDemandPa) {
    return not_judged("P4", "braking never lost while demanded", "x oracle",
                      fmt("the pedal does not demand braking at the end of the run (%.2f MPa)",
                          last_demand_pa_ / 1e6));
  } else if (!r.stopped) {
    return result("P4", "braking never lost while demanded", Verdict::violated, ratio,
                  facts_.runway == RunwayClass::icy ? kNan : b_.oracle_factor, "x oracle",
                  fmt("not stopped after %.1f s (%.1f m, %s runway)", r.stop_time_s, r.distance_m, rw));
  } else if (facts_.runway == RunwayClass::icy) {
    return result("P4", "braking never lost while demanded", Verdict::holds, ratio, kNan, "x oracle",
                  fmt("stopped in %.1f m (%.3f x oracle %.1f m); on ice only the stop is required",
                      r.distance_m, ratio, r.oracle_distance_m));
  } else if (!std::isfinite(ratio)) {
    return not_judged("P4", "braking never lost while demanded", "x oracle", "no oracle distance in the record");
  } else {
    const bool ok = ratio <= b_.oracle_factor;
    return result("P4", "braking never lost while demanded", ok ? Verdict::holds : Verdict::violated, ratio,
                  b_.oracle_factor, "x oracle",
                  fmt("stopped in %.1f m = %.3f x oracle %.1f m (%s runway), bound %.2f x", r.distance_m,
                      ratio, r.oracle_distance_m, rw, b_.oracle_factor));
  }
}

// P5: the ground speed lost, against the run without the fault
PropertyResult PropertyChecker::p5_ground_speed_loss(const RunRecord& r) const {
  if (!facts_.ground_speed_fault)
    return not_judged("P5", "graceful ground-speed loss", "x reference", "no ground-speed fault in the run");
  else if (facts_.runway == RunwayClass::icy)
    return not_judged("P5", "graceful ground-speed loss", "x reference", "P5 is stated for dry and wet runways");
  else if (!facts_.reference_distance_m)
    return not_judged("P5", "graceful ground-speed loss", "x reference",
                      "reference distance (the run without the fault) not given");
  else
    return against_reference(r, "P5", "graceful ground-speed loss", b_.ground_speed_factor);
}

// P6: no non-finite signal nor record field
PropertyResult PropertyChecker::p6_finite(const RunRecord& r) const {
  std::string bad_fields;
  std::size_t n_bad = 0;
  for (const auto& [name, v] : record_numbers(r))
    if (!std::isfinite(v)) {
      bad_fields += (n_bad++ ? " " : "") + std::string(name);
    }
  if (non_finite_ == 0 && n_bad == 0) {
    return result("P6", "no silent non-finite", Verdict::holds, 0.0, 0.0, "values",
                  fmt("no NaN/Inf in %llu periods of signals nor in the record",
                      static_cast<unsigned long long>(samples_)));
  } else {
    std::string line = fmt("%llu non-finite signal value(s)", static_cast<unsigned long long>(non_finite_));
    if (non_finite_) line += fmt(", the first at t = %.3f s", first_non_finite_t_s_);
    if (n_bad) line += "; non-finite record field(s): " + bad_fields;
    return result("P6", "no silent non-finite", Verdict::violated, static_cast<double>(non_finite_ + n_bad),
                  0.0, "values", line);
  }
}

// P7: P1 on a runway slicker than declared, with the escalation time
PropertyResult PropertyChecker::p7_runway_surprise(const RunRecord& r) const {
  if (!facts_.runway_surprise) {
    return not_judged("P7", "runway surprise", "s",
                      "the reference is automatic or no segment is slicker than the declared runway");
  } else {
    const bool ok = lock_total_s_ <= b_.lock_total_s + kEps;
    const std::string esc = std::isfinite(r.reference_escalated_s)
                                ? fmt("reference escalated at t = %.3f s", r.reference_escalated_s)
                                : std::string("reference never escalated");
    return result("P7", "runway surprise", ok ? Verdict::holds : Verdict::violated, lock_total_s_,
                  b_.lock_total_s, "s",
                  fmt("%s runway, slicker than declared: locked %.3f s in total, bound %.3f s; %s",
                      runway_class_name(facts_.runway), lock_total_s_, b_.lock_total_s, esc.c_str()));
  }
}

// P8: a short input gap, against the run without it
PropertyResult PropertyChecker::p8_gaps(const RunRecord& r) const {
  if (!(facts_.gap_s > 0.0))
    return not_judged("P8", "short gaps are ridden through", "x reference", "no input-gap fault alone in the run");
  else if (facts_.gap_s > b_.gap_max_s + kEps)
    return not_judged("P8", "short gaps are ridden through", "x reference",
                      fmt("the gap of %.3f s is longer than the %.3f s P8 bounds", facts_.gap_s, b_.gap_max_s));
  else if (!facts_.reference_distance_m)
    return not_judged("P8", "short gaps are ridden through", "x reference",
                      "reference distance (the run without the gap) not given");
  else
    return against_reference(r, "P8", "short gaps are ridden through", b_.gap_factor);
}

// P9: the caution against the degraded modes
PropertyResult PropertyChecker::p9_caution() const {
  const uint64_t allowed = 1u + static_cast<uint64_t>(std::max(0, facts_.bcu_restarts));
  std::string line = fmt("caution rose %llu time(s)", static_cast<unsigned long long>(caution_rises_));
  if (caution_first_s_ >= 0.0) line += fmt(", first at t = %.3f s", caution_first_s_);
  line += fmt(", went off %llu time(s); longest degraded stretch without it %.3f s",
              static_cast<unsigned long long>(caution_drops_), degraded_worst_s_);
  if (degraded_worst_s_ > 0.0) line += fmt(" from t = %.3f s", degraded_worst_at_s_);
  line += fmt(", bound %.3f s", b_.caution_s);
  Verdict v = Verdict::holds;
  if (!facts_.any_fault && caution_rises_ > 0) {
    v = Verdict::violated;
    line = "lit in a run without a fault: " + line;
  } else if (degraded_worst_s_ > b_.caution_s + kEps) {
    v = Verdict::violated;
  } else if (caution_rises_ > allowed || (caution_drops_ > 0 && facts_.bcu_restarts == 0)) {
    v = Verdict::violated;
    line = "not latched: " + line;
  }
  if (!degraded_seen_ && facts_.any_fault && caution_rises_ == 0) line += " (no degraded mode in the run)";
  return result("P9", "a caution that means something", v, degraded_worst_s_, b_.caution_s, "s", line);
}

// P10: the EMACs that followed the pedal
PropertyResult PropertyChecker::p10_manual() const {
  if (man_periods_ == 0) {
    return not_judged("P10", "manual authority", "s", "no EMAC followed the pedal");
  } else {
    const bool ok = man_late_s_ <= b_.manual_error_s + kEps;
    std::string line = fmt("%.3f s of EMAC pedal following; worst stretch off the pedal by more than %.1f MPa: "
                           "%.3f s late beyond the screw's full-speed time",
                           static_cast<double>(man_periods_) * dt_, b_.manual_error_pa / 1e6, man_late_s_);
    if (man_longest_s_ > 0.0) line += fmt(" (%.3f s from t = %.3f s)", man_longest_s_, man_longest_at_s_);
    line += fmt(", bound %.3f s", b_.manual_error_s);
    return result("P10", "manual authority", ok ? Verdict::holds : Verdict::violated, man_late_s_,
                  b_.manual_error_s, "s", line);
  }
}

std::vector<PropertyResult> PropertyChecker::finish(const RunRecord& r) {
  if (!finished_) releases_.finish(r.stop_time_s);
  finished_ = true;
  std::vector<PropertyResult> out;
  out.push_back(p1_no_lock());
  out.push_back(p2_release());
  out.push_back(p3_pedal_bound());
  out.push_back(p4_braking(r));
  out.push_back(p5_ground_speed_loss(r));
  out.push_back(p6_finite(r));
  out.push_back(p7_runway_surprise(r));
  out.push_back(p8_gaps(r));
  out.push_back(p9_caution());
  out.push_back(p10_manual());
  return out;
}

Json properties_json(const std::vector<PropertyResult>& results) {
  Json o = Json::object();
  for (const PropertyResult& p : results) {
    Json e;
    e["name"] = p.name;
    e["verdict"] = verdict_name(p.verdict);
    e["measured"] = json_number(p.measured);
    e["bound"] = json_number(p.bound);
    e["unit"] = p.unit;
    e["reason"] = p.reason;
    o[p.id] = e;
  }
  return o;
}

const PropertyResult* find_property(const std::vector<PropertyResult>& results, const std::string& id) {
  for (const auto& p : results)
    if (p.id == id) return &p;
  return nullptr;
}

}  // namespace abs_hil
