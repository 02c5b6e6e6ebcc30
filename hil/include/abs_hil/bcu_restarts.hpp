// The bcu_restart and bcu_hang faults as a schedule: the part of the fault
// injector a BCU process needs (abs-bcu, abs-replay-bcu re-initialise their
// firmware themselves at the restart times of their parameter file's
// [test_hooks]), with nothing of the plant or the scenario.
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

namespace abs_hil {

// A fault of the BCU's task: a restart, or a hang of duration_s (0: to the end).
struct BcuTaskFault {
  bool hang;
  double start_s;     // s after brake application
  double duration_s;
};

// Whether a fault of [start_s, start_s + duration_s) (duration 0: to the end)
// is active in the period that starts at t_s (s after brake application; half
// a period of tolerance, so that start = k dt starts in period k). The one rule
// of every [[fault]] entry's window.
bool fault_window_active(double start_s, double duration_s, double t_s, double dt_s);

class BcuRestartSchedule {
 public:
  BcuRestartSchedule(const std::vector<BcuTaskFault>& faults, double dt_s);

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
  std::vector<BcuTaskFault> restarts_;
  std::vector<bool> fired_;
  std::vector<BcuTaskFault> hangs_;
  std::vector<bool> reset_;            // ... ended by the watchdog
  bool hung_ = false;
  double hung_s_ = 0.0;                // how long the watchdog has not been serviced
  double dt_;
  bool due_ = false;
};

}  // namespace abs_hil
