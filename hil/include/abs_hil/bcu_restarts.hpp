// The scenario's bcu_restart and bcu_hang faults as a schedule: the part of
// the fault injector a BCU process needs (abs-bcu, abs-replay-bcu
// re-initialise their firmware themselves), with nothing of the plant.
// FaultInjector uses the same schedule, so the rule of when a restart fires
// exists once.
//
// bcu_hang: the BCU's period task does not complete (an overrun, a stuck
// loop): it neither steps, nor sends, nor takes in frames. The F28335's
// watchdog (hal/c28x/c28x_sysctrl.c: 256 counts of OSCCLK / 512 at 30 MHz,
// 4.37 ms) is serviced at the end of every period, so a hang longer than
// that resets the chip: the BCU restarts (as bcu_restart) in the period the
// counter runs out, and the reset ends the hang. A shorter one is an overrun
// the BCU resumes from as it was.
#pragma once

#include <cstddef>
#include <vector>

#include "abs_hil/scenario.hpp"

namespace abs_hil {

class BcuRestartSchedule {
 public:
  BcuRestartSchedule(const std::vector<FaultConfig>& faults, double dt_s);

  // The period that starts at t_s (s since brake application) begins: a
  // bcu_restart fault that becomes active now fires (each fires once).
  void begin_period(double t_s);

  // True once after a begin_period in which a restart fired.
  bool restart_bcu();

  // The BCU's task does not run this period (a bcu_hang, not yet ended by
  // the watchdog).
  bool hung() const { return hung_; }

  bool any() const { return !restarts_.empty() || !hangs_.empty(); }
  bool any_hang() const { return !hangs_.empty(); }

  // The watchdog's time-out (s): TMS320F28335, prescale 1, OSCCLK 30 MHz.
  static constexpr double kWatchdogTimeoutS = 256.0 * 512.0 / 30.0e6;

 private:
  std::vector<FaultConfig> restarts_;  // the bcu_restart entries only
  std::vector<bool> fired_;
  std::vector<FaultConfig> hangs_;     // the bcu_hang entries
  std::vector<bool> reset_;            // ... ended by the watchdog
  bool hung_ = false;
  double hung_s_ = 0.0;                // how long the watchdog has not been serviced
  double dt_;
  bool due_ = false;
};

}  // namespace abs_hil
