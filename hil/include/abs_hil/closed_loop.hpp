// The closed loop, written once: the plant, its bus nodes (RDU, EMACs,
// cockpit), the scenario's fault injector and the scorer on one side, the BCU
// behind a link on the other. Two links exist: InProcessLink (the firmware
// linked into this process, abs-sim and the tests) and the bus link of
// abs-plant (hil/plant/plant_process.cpp: the frames over LCM, SocketCAN or
// SLCAN to another process or a target). Every signal goes through the
// project's codec exactly as on the bus, whichever link carries it.
#pragma once

#include <cmath>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <functional>

#include "abs_hil/bcu_params.hpp"
#include "abs_hil/bus_nodes.hpp"
#include "abs_hil/faults.hpp"
#include "abs_hil/scenario.hpp"
#include "abs_hil/scoring.hpp"
#include "abs_plant/abs_plant.hpp"

extern "C" {
#include "abs/bcu.h"
#include "app/bcu_task.h"
}

namespace abs_hil {

// What a link sees once a period is over: the plant holds the EMACs'
// commands and the scorer has its sample.
struct PeriodDone {
  uint64_t k;                                  // period index
  const abs_plant::PlantState& st;             // plant state at the start of the period
  const double* held;                          // command each EMAC applies, rad/s (n_wheels values)
  const PlantNodes& nodes;
  const FaultInjector& faults;
  const std::vector<abs_can_frame_t>& from_bcu;  // the BCU's frames, before the fault injector
};

// The EMACs' own pedal path for this aircraft (its motor: c_b, L_0, w_max).
inline EmacFallback emac_fallback_of(const Scenario& sc) {
  EmacFallback f;
  f.g2_pa_per_rad = sc.aircraft.cb * sc.aircraft.l0 / (2.0 * M_PI);
  f.w_max_radps = sc.aircraft.w_max;
  f.wheel_radius_m = sc.aircraft.wheel_radius;
  return f;
}

// The pedal limit of the crew's anti-skid-inoperative technique
// ([pilot.caution_response] max_demand_pa, or by the runway condition reported
// to the crew: the declared runway, else the slickest segment's class): dry 3 MPa,
// wet 2 MPa, icy 0.2 MPa, the highest constant pedal of each class that locks
// no wheel of the reference aircraft from 80 m/s (docs/scenarios.md).
double technique_demand_pa(const Scenario& sc);

// The pilot of [pilot.caution_response], fed every period with the last
// BCU_STATUS the cockpit received: once the caution and MANUAL have stood
// together (or BCU_STATUS has been silent for kStatusSilentPeriods) for
// reaction_s, the pilot releases the pedal for release_s and then keeps it at
// most at the technique's demand (a loss of braking drill: brake pedals
// release, anti-skid off, brake pedals press with a pressure limit; the
// release frees a wheel the full pedal locked before the pilot knew, which
// the light technique pedal alone spins up only slowly on ice). Once
// anti-skid has been back (no MANUAL) for reaction_s, the pedal is the
// profile's again. A change that goes before the pilot acts is not acted on.
class ReactingPilot {
 public:
  ReactingPilot(double reaction_s, double limit_pa, double release_s = 0.0)
      : reaction_s_(reaction_s), limit_pa_(limit_pa), release_s_(release_s) {}
  void see(double t, bool status_seen, uint16_t status_word, uint32_t status_age_periods, abs_plant::Plant& plant);
  double reacted_s() const { return reacted_s_; }

 private:
  double reaction_s_;
  double limit_pa_;
  double release_s_;
  double release_until_ = std::nan("");  // the pedal held released until then
  double since_ = std::nan("");
  bool limiting_ = false;
  double reacted_s_ = std::nan("");
};

// The BCU side of the loop, one exchange per period.
class BcuLink {
 public:
  virtual ~BcuLink() = default;
  // The scenario's bcu_restart fault fires this period (before the exchange).
  virtual void restart_bcu() = 0;
  // A bcu_hang stands this period: the BCU's task does not run (the frames to
  // it are lost, it sends none). A BCU process applies its own schedule
  // (abs-bcu refuses bcu_hang): only the in-process BCU hangs here.
  virtual void hang_bcu(bool) {}
  // Hands the period's plant frames (after the fault injector) to the BCU,
  // lets it run its period and fills from_bcu (cleared by the driver) with
  // the frames it answered. False ends the run; failure() says why.
  virtual bool exchange(uint64_t k, const abs_plant::PlantState& st, const std::vector<abs_can_frame_t>& to_bcu,
                        std::vector<abs_can_frame_t>& from_bcu) = 0;
  // After the plant has the held commands and the scorer the period's sample.
  virtual void period_done(const PeriodDone&) {}
  virtual std::string failure() const { return "the BCU link failed"; }
};

struct LoopResult {
  bool completed = false;   // false: the link failed (failure says why), no record
  std::string failure;
  uint64_t periods = 0;     // periods run (the index the loop ended at)
  RunRecord record;
};

// Runs the scenario (substeps as given in sc.simulation) with the BCU behind
// link: per period state -> stop check -> [faults: begin_period, plant,
// bcu_restart] -> measure -> [faults: sensors] -> sensor frames -> [faults:
// to_bcu] -> link.exchange -> [faults: to_plant] -> PlantNodes::receive ->
// EMAC-held commands -> Scorer::sample -> link.period_done -> Plant::step.
// The record's distance and time are interpolated to the stop-speed crossing.
// refs: the scenario's oracle and actuator-bound distances (stop_references)
// when the caller has them already; NaN computes them here, before the first
// period. A real-time plant computes them before it takes its CPU, because each
// is a whole simulated stop (the oracle 6-7 ms for dry.toml, 22 ms under the
// sanitizers; the bound a few times that) that would hold the CPU a
// free-running BCU shares with it.
LoopResult run_closed_loop(const Scenario& sc, const std::string& algorithm, BcuLink& link,
                           bool progress, StopReferences refs = {});

// What RunOptions::on_period sees after each period's BCU step.
struct PeriodView {
  uint64_t k;                        // period index
  const abs_plant::PlantState& st;   // plant state at the start of the period
  const abs_bcu_t& bcu;
  const PlantNodes& nodes;
  const abs_can_frame_t* bcu_out;    // frames the BCU produced this period
  uint16_t n_out;
  const FaultInjector& faults;
};

struct RunOptions {
  std::string algorithm;        // empty: the scenario's
  std::ostream* trace = nullptr;  // CSV trace, one row every trace_every periods
  int trace_every = 1;
  int substeps = 0;             // 0: the scenario's minimum RK4 sub-steps
  bool progress = false;        // print progress to stderr
  std::function<void(const PeriodView&)> on_period;  // called every period (tests)
};

// The firmware in this process, through the one BCU task of every target
// (hal/app/bcu_task.c) on the loop HAL (hal/loop/loop_hal.h): each period the
// plant's frames go into the loop HAL's queue, abs_bcu_task_period drains them
// into the BCU, steps it, sends its frames and drives the fault output, and
// the frames sent come back out. Writes the trace (BCU signals read from the
// instance) and calls on_period. One in-process link at a time per process
// (the loop HAL is the process's HAL).
class InProcessLink : public BcuLink {
 public:
  InProcessLink(const Scenario& sc, const abs_bcu_params_t& params, const RunOptions& opt);
  void restart_bcu() override;
  // The end of a hang the watchdog did not end is an overrun of the task that
  // hung: the loop HAL reports it to the task's next step (abs_loop_hal_overrun).
  void hang_bcu(bool hung) override;
  bool exchange(uint64_t k, const abs_plant::PlantState& st, const std::vector<abs_can_frame_t>& to_bcu,
                std::vector<abs_can_frame_t>& from_bcu) override;
  void period_done(const PeriodDone& d) override;
  const abs_bcu_t& bcu() const { return bcu_; }
  std::string failure() const override { return failure_; }
  // The fault output the task drove after the last period (HAL_FAULT_BCU).
  bool fault_output() const { return task_.fault_output; }

 private:
  abs_bcu_params_t params_;
  const RunOptions& opt_;
  int n_;
  float dt_;
  float g2_;
  static constexpr uint16_t kTxCap = 4;
  static constexpr uint16_t kOutCap = 8;
  abs_bcu_t bcu_;
  abs_bcu_task_t task_;
  abs_can_frame_t tx_[kTxCap];
  abs_can_frame_t out_[kOutCap];
  uint16_t n_out_ = 0;
  std::string failure_ = "the BCU link failed";
  bool hung_ = false;
};

// abs-sim's run: run_closed_loop with an InProcessLink.
RunRecord run_in_process(const Scenario& sc, const RunOptions& opt);

}  // namespace abs_hil
