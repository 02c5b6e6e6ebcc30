// The scores of SPEC section 6 and the JSON result record of section 8.
// Computed from what crosses the bus and the plant's true state only, so the
// in-process run, lockstep and real time over any transport score alike.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "abs_hil/json.hpp"
#include "abs_hil/rt_timing.hpp"
#include "abs_hil/scenario.hpp"
#include "abs_plant/plant.hpp"

namespace abs_hil {

// What a stop is measured against: the oracle (every main wheel at the peak
// from brake application) and the actuator bound. NaN: not computed yet.
struct StopReferences {
  double oracle_m = std::nan("");
  double actuator_bound_m = std::nan("");
};

// Both, for scenario sc (a whole simulated stop each: a real-time plant
// computes them before it takes its CPU).
StopReferences stop_references(const abs_hil::Scenario& sc);

struct RunRecord {
  std::string scenario;
  std::string algorithm;
  bool stopped = false;
  double distance_m = 0.0;
  double stop_time_s = 0.0;
  double oracle_distance_m = 0.0;
  double oracle_ratio = 0.0;
  // the shortest stop any controller could make with this actuator
  // (abs_plant::actuator_bound_run, docs/performance.md), and distance / it
  double actuator_bound_distance_m = 0.0;
  double actuator_bound_ratio = 0.0;
  std::string lambda_mode = "fixed";  // "auto": the BCU finds the peak (lambda_d, lambda_p are null)
  double lambda_d = 0.0;
  double lambda_p = 0.0;
  double max_slip = 0.0;              // any wheel, while anti-skid active
  double max_slip_after_onset = 0.0;  // same, after the first 0.3 s of braking
  double max_overshoot = 0.0;         // max(lambda - lambda_d) while active
  double slip_rms_error = 0.0;        // RMS(lambda - lambda_d) while active, after 0.3 s
  double slip_efficiency = 0.0;       // int mu(lambda) / int mu_peak while active
  double trigger_ratio = 0.0;         // command frames / periods
  double chattering = 0.0;            // total variation of held w_m per second, mean over wheels (rad/s^2)
  double bus_load = 0.0;              // fraction of 1 Mbit/s, worst-case stuffing
  double locked_wheel_s = 0.0;        // time with any slip > 0.9 while V > 5 m/s
  double max_time_over_peak_s = 0.0;  // longest stretch with a slip > current surface's peak slip + 0.03, while active
  double antiskid_time_s = 0.0;
  // Longest pedal release (ReleaseTracker): from the demand reaching zero to
  // every brake below 0.5 MPa; NaN (JSON null) when the pedal is never released.
  double release_time_s = std::numeric_limits<double>::quiet_NaN();
  // First time a BCU_STATUS frame reported ABS_STATUS_REF_ESCALATED (a fixed
  // reference abandoned for the automatic one, P7); NaN (null) when never.
  double reference_escalated_s = std::numeric_limits<double>::quiet_NaN();
  // The cockpit caution as BCU_STATUS frames showed it (ABS_STATUS_CAUTION):
  // the first time it was lit (NaN, null: never) and how many times it rose;
  // the first time a channel was MANUAL (ABS_STATUS_MANUAL) and the time the
  // reacting pilot took up the anti-skid-inoperative technique (NaN: never).
  double caution_first_s = std::numeric_limits<double>::quiet_NaN();
  uint64_t caution_rises = 0;
  double manual_first_s = std::numeric_limits<double>::quiet_NaN();
  double pilot_reacted_s = std::numeric_limits<double>::quiet_NaN();
  uint64_t periods = 0;
  uint64_t command_frames = 0;
  std::string transport = "inprocess";
  std::string mode = "inprocess";
  // real-time runs only (negative: not measured)
  int64_t deadline_misses = -1;
  double latency_p50_us = -1.0, latency_p99_us = -1.0, latency_max_us = -1.0;
  bool has_timing = false;  // real time: the timing verdict (rt_timing.hpp) is in the record
  RtTiming timing;
};

// Pedal releases of a run (SPEC section 9). A release starts in the first
// period whose pedal demand is zero (<= 0) after it was above the BCU's minimum
// demand (0.1 MPa) and ends in the first period in which every brake pressure
// is below 0.5 MPa. A release still open when the demand comes back above the
// minimum demand, or when the run ends, lasts until then and is not completed.
class ReleaseTracker {
 public:
  static constexpr double kMinDemandPa = 0.1e6;       // the BCU's min_demand_pa (docs/safety.md)
  static constexpr double kReleasedPressurePa = 0.5e6;

  struct Release {
    double t_s = 0.0;         // the demand reached zero
    double duration_s = 0.0;  // until every brake was below 0.5 MPa (or the re-apply / the end)
    bool completed = false;   // every brake fell below 0.5 MPa
    bool reapplied = false;   // ended by the pedal coming back before that
  };

  // One period: its time, the pedal demand and the highest brake pressure.
  void sample(double t_s, double demand_pa, double max_pressure_pa);
  // The run ended at t_end_s: an open release lasts until then.
  void finish(double t_end_s);
  const std::vector<Release>& releases() const { return releases_; }
  // Longest release, NaN when there is none.
  double longest_s() const;

 private:
  std::vector<Release> releases_;
  bool armed_ = false;  // the demand was above the minimum since the last zero
  bool open_ = false;   // releases_.back() is still running
};

class Scorer {
 public:
  // lambda_d, lambda_p: NaN when the BCU runs lambda_d = "auto" (slip error
  // statistics are then not defined and reported as null); refs: the
  // scenario's oracle and actuator-bound distances, each NaN to compute it here
  Scorer(const abs_hil::Scenario& sc, const std::string& algorithm, double lambda_d, double lambda_p,
         StopReferences refs = {});

  // One BCU period: plant state at its start, the EMAC-held commands after the
  // period's frames, the wheel modes last reported by BCU_STATUS (2 bits per
  // wheel), the worst-case bits of every frame of the period, and how many
  // of them were command frames, and the status word last reported.
  void sample(const abs_plant::PlantState& st, const double* held_cmd, uint16_t wheel_modes,
              unsigned bus_bits, unsigned cmd_frames, uint16_t status_word = 0u);
  // The run ended at plant state st.
  RunRecord finish(const abs_plant::PlantState& st, bool stopped);

 private:
  const abs_hil::Scenario& sc_;
  std::vector<double> mu_peak_;  // per runway segment, derived once
  RunRecord r_;
  double dt_;
  int n_;
  double prev_cmd_[4] = {0, 0, 0, 0};
  bool caution_prev_ = false;
  bool have_prev_ = false;
  double tv_ = 0.0;
  double sq_ = 0.0, sq_time_ = 0.0;
  double mu_int_ = 0.0, mu_peak_int_ = 0.0;
  double bits_ = 0.0;
  std::vector<double> lambda_peak_;  // per runway segment
  double over_peak_run_ = 0.0;
  ReleaseTracker releases_;
};

// The JSON result record (SPEC section 8; numbers as abs_hil/json.hpp says).
Json record_json(const RunRecord& r);
// Its text, as abs-sim --json and abs-plant --json write it.
std::string to_json(const RunRecord& r);
// The human-readable summary abs-sim and abs-hil print.
std::string summary(const RunRecord& r);

}  // namespace abs_hil
