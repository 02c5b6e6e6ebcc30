// Safety properties of one braking run (SPEC section 9, docs/scenarios.md
// "Property checker"). Fed once per BCU period, like abs_hil::Scorer::sample,
// with the plant's true state and the pedal demand, then judged with the run's
// facts and its record.
//
//   P1 no lock              slip > 0.9 while V > 5 m/s for at most 0.1 s in total (any wheel)
//   P2 release authority    every brake < 0.5 MPa within 0.25 s of every pedal release
//   P3 pedal is a bound     no pressure above demand + 0.3 MPa for more than 50 ms in one stretch
//                           beyond the time the screw needs at full speed to shed the excess
//   P4 braking not lost     stops, within 2.5 x the oracle distance on dry and wet (ice: stops)
//   P5 ground-speed loss    with a ground-speed fault: distance <= 1.15 x the run without it
//   P6 no silent non-finite no NaN/Inf in any sampled signal or record field
//   P7 runway surprise      a fixed reference on a runway slicker than declared
//                           (or than its first segment): P1 still holds
//   P8 short gaps           a gap fault of at most 10 ms: distance <= 1.003 x the run without it
//   P9 the caution          lit (BCU_STATUS ABS_STATUS_CAUTION) within 0.1 s of any period in which
//                           the BCU reports a channel DEGRADED or MANUAL or an EMAC follows the
//                           pedal; never goes off once lit (a BCU restart may relight it); never
//                           lit in a run without a fault
//   P10 manual authority    while an EMAC follows the pedal (the BCU's MANUAL or its own fallback),
//                           |pressure - demand| > 0.3 MPa for at most 50 ms in one stretch beyond
//                           the time the screw needs at full speed
//
// In manual braking P1 is judged with the reacting pilot (SPEC section 9): a
// lock while anti-skid is inoperative counts only once the pilot could have
// acted, i.e. after the first reaction_s + 0.5 s of a manual stretch (the
// pilot's reaction to the caution, then the wheel's spin-up once the pedal is
// eased) and not in the first 0.5 s after the stretch ends; those seconds are
// reported apart. P4 keeps its 2.5 x bound in manual (docs/scenarios.md).
//
// A property that needs an input the caller did not give, or that does not
// apply to the run (no release, no ground-speed fault, no short gap), is
// "not judged", never "holds".
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "abs_hil/scoring.hpp"
#include "abs_hil/scenario.hpp"
#include "abs_plant/plant.hpp"

namespace abs_hil {

enum class Verdict { holds, violated, not_judged };

const char* verdict_name(Verdict v);  // "holds", "violated", "not_judged"

struct PropertyResult {
  std::string id;        // "P1" ...
  std::string name;      // "no lock" ...
  Verdict verdict = Verdict::not_judged;
  double measured = 0.0; // the figure judged on (NaN when there is none)
  double bound = 0.0;    // the limit it was judged against (NaN when there is none)
  std::string unit;      // of measured and bound
  std::string reason;    // one line: what was measured, against what
};

// The runway class of P4: the slickest segment of the scenario decides
// (peak friction below 0.3: icy; below 0.95: wet; else dry).
enum class RunwayClass { dry, wet, icy };
const char* runway_class_name(RunwayClass c);
RunwayClass classify_runway(const abs_hil::Scenario& sc);
RunwayClass classify_peak_mu(double mu_peak);

// What the checker needs to know about the run besides its samples.
struct RunFacts {
  RunwayClass runway = RunwayClass::dry;
  bool ground_speed_fault = false;  // a [[fault]] on signal = "ground_speed" (P5)
  // Fastest pressure change of the EMA, c_b L_0 w_max / (2 pi), Pa/s (P3); 0:
  // not known, P3 then judges the bare stretch.
  double pressure_slew_pa_s = 0.0;
  // A fixed reference and a segment slicker than the runway declared (by
  // default the first segment) (P7).
  bool runway_surprise = false;
  // Longest input gap injected (frame_loss or sensor_dropout with probability 1
  // and a duration), s; negative when there is none, or when a fault of another
  // kind would make the run no "gap only" run (P8).
  double gap_s = -1.0;
  // Distance of the same scenario without its fault (P5, P8); not given: those
  // properties are not judged.
  std::optional<double> reference_distance_m;
  // P9: the scenario injects a fault (else the caution must never light), and
  // how many of them restart the BCU (each may relight it).
  bool any_fault = false;
  int bcu_restarts = 0;
  // P1 in manual: the pilot's reaction to the caution ([pilot.caution_response]).
  double caution_reaction_s = 1.0;
};

// Facts derivable from the scenario (runway class, fault kinds); the caller
// adds reference_distance_m.
RunFacts facts_from_scenario(const abs_hil::Scenario& sc);

// One BCU period as the checker sees it.
struct PropertySample {
  double t_s = 0.0;
  double V_mps = 0.0;
  double demand_pa = 0.0;   // pilot pedal demand
  int n_wheels = 0;
  std::array<double, abs_plant::kMaxWheels> slip{};
  std::array<double, abs_plant::kMaxWheels> pressure_pa{};
  // Further signals of the period to check for P6 (trace signals: BCU outputs,
  // held commands, ...); may be null when n_signals is 0.
  const double* signals = nullptr;
  std::size_t n_signals = 0;
  // The last BCU_STATUS the cockpit received (P1 in manual, P9) and which EMACs
  // follow the pedal this period (P9, P10).
  bool status_seen = false;
  uint16_t status_word = 0;
  uint32_t status_age_periods = 0;  // periods since that frame
  std::array<bool, abs_plant::kMaxWheels> follows_pedal{};
  // No EMAC has a valid command of the BCU to apply (the command link lost:
  // the screws hold, then take the pedal path): anti-skid is lost (P1 in manual, P9).
  bool command_lost = false;
};

// The cockpit annunciates a BCU whose BCU_STATUS frames have stopped for this
// many periods (ten status intervals) as anti-skid inoperative, latched for the
// landing: what the crew sees when the bus, not the BCU, carries the failure.
// The reacting pilot and P9 read the caution so.
constexpr uint32_t kStatusSilentPeriods = 100;
// P9: a caution that is lit and off again before this (s after brake
// application) is the BCU's power-up display, not counted
constexpr double kPowerUpS = 0.1;

// The true state of the plant at the start of a period (demand from st.demand_pa).
PropertySample sample_of(const abs_plant::PlantState& st, const double* signals = nullptr,
                         std::size_t n_signals = 0);

struct PropertyBounds {
  double lock_slip = 0.9;
  double lock_speed_mps = 5.0;
  double lock_total_s = 0.1;            // P1
  double release_s = 0.25;              // P2 (pressure level: ReleaseTracker::kReleasedPressurePa)
  double over_demand_pa = 0.3e6;        // P3
  double over_demand_s = 0.050;         // P3
  double oracle_factor = 2.5;           // P4
  double ground_speed_factor = 1.15;    // P5
  double gap_max_s = 0.010;             // P8: gaps judged
  double gap_factor = 1.003;            // P8
  double manual_spinup_s = 0.5;         // P1 in manual: the wheel's spin-up after the pedal eases
  double caution_s = 0.1;               // P9
  double manual_error_pa = 0.3e6;       // P10
  double manual_error_s = 0.050;        // P10
};

class PropertyChecker {
 public:
  explicit PropertyChecker(RunFacts facts, double period_s, PropertyBounds bounds = PropertyBounds{});

  void sample(const PropertySample& s);
  void sample(const abs_plant::PlantState& st, const double* signals = nullptr, std::size_t n_signals = 0) {
    sample(sample_of(st, signals, n_signals));
  }

  // Judges the run that ended with record r (its end time closes an open release).
  std::vector<PropertyResult> finish(const RunRecord& r);

 private:
  // one property's part of a period (sample) and its verdict (finish)
  void sample_finite(const PropertySample& s, int n);
  bool sample_lock(const PropertySample& s, int n, uint16_t sw);
  void sample_caution(const PropertySample& s, uint16_t sw, bool manual);
  double sample_over_demand(const PropertySample& s, int n);
  void sample_manual(const PropertySample& s, int n);
  PropertyResult against_reference(const RunRecord& r, const char* id, const char* name, double factor) const;
  PropertyResult p1_no_lock() const;
  PropertyResult p2_release() const;
  PropertyResult p3_pedal_bound() const;
  PropertyResult p4_braking(const RunRecord& r) const;
  PropertyResult p5_ground_speed_loss(const RunRecord& r) const;
  PropertyResult p6_finite(const RunRecord& r) const;
  PropertyResult p7_runway_surprise(const RunRecord& r) const;
  PropertyResult p8_gaps(const RunRecord& r) const;
  PropertyResult p9_caution() const;
  PropertyResult p10_manual() const;

  RunFacts facts_;
  double dt_;
  PropertyBounds b_;
  uint64_t samples_ = 0;
  double lock_total_s_ = 0.0;
  std::array<double, abs_plant::kMaxWheels> over_run_s_{};
  std::array<double, abs_plant::kMaxWheels> over_excess_pa_{};  // largest excess of the current stretch
  double over_late_s_ = 0.0;     // worst stretch less the time the screw needed
  double over_need_s_ = 0.0;
  double over_longest_s_ = 0.0;
  double over_longest_at_s_ = 0.0;
  double over_worst_pa_ = 0.0;   // largest pressure - demand seen, Pa
  ReleaseTracker releases_;
  double last_demand_pa_ = 0.0;
  double lock_excused_s_ = 0.0;  // P1: locked in manual before the pilot could act
  double manual_since_ = -1.0;   // start of the current manual stretch (-1: none)
  double manual_last_ = -1e9;    // last period in manual
  bool caution_prev_ = false;    // P9
  bool silent_lit_ = false;      // P9: the cockpit's own annunciation of a silent BCU (latched)
  uint64_t caution_rises_ = 0;
  uint64_t caution_drops_ = 0;
  double caution_first_s_ = -1.0;
  double degraded_wait_s_ = 0.0;  // degraded without the caution, current stretch
  double degraded_worst_s_ = 0.0;
  double degraded_worst_at_s_ = 0.0;
  bool degraded_seen_ = false;
  std::array<double, abs_plant::kMaxWheels> man_run_s_{};  // P10
  std::array<double, abs_plant::kMaxWheels> man_excess_pa_{};
  double man_late_s_ = 0.0;
  double man_longest_s_ = 0.0;
  double man_longest_at_s_ = 0.0;
  uint64_t man_periods_ = 0;
  uint64_t non_finite_ = 0;
  double first_non_finite_t_s_ = -1.0;
  bool finished_ = false;
};

// Property results as a JSON object {"P1": {"name", "verdict", "measured",
// "bound", "unit", "reason"}, ...}, in the order of `results`.
Json properties_json(const std::vector<PropertyResult>& results);

// The result with this id (nullptr when absent).
const PropertyResult* find_property(const std::vector<PropertyResult>& results, const std::string& id);

}  // namespace abs_hil
