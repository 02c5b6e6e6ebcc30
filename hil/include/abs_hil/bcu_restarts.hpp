// The scenario's bcu_restart faults as a schedule: the part of the fault
// injector a BCU process needs (abs-bcu, abs-replay-bcu re-initialise their
// firmware themselves), with nothing of the plant. FaultInjector uses the
// same schedule, so the rule of when a restart fires exists once.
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

  bool any() const { return !restarts_.empty(); }

 private:
  std::vector<FaultConfig> restarts_;  // the bcu_restart entries only
  std::vector<bool> fired_;
  double dt_;
  bool due_ = false;
};

}  // namespace abs_hil
