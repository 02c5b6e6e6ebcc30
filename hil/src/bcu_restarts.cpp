#include "abs_hil/bcu_restarts.hpp"

namespace abs_hil {

BcuRestartSchedule::BcuRestartSchedule(const std::vector<FaultConfig>& faults, double dt_s) : dt_(dt_s) {
  for (const FaultConfig& f : faults)
    if (f.kind == "bcu_restart") restarts_.push_back(f);
  fired_.assign(restarts_.size(), false);
}

void BcuRestartSchedule::begin_period(double t_s) {
  for (std::size_t i = 0; i < restarts_.size(); ++i) {
    if (!fired_[i] && fault_active(restarts_[i], t_s, dt_)) {
      fired_[i] = true;
      due_ = true;
    }
  }
}

bool BcuRestartSchedule::restart_bcu() {
  const bool r = due_;
  due_ = false;
  return r;
}

}  // namespace abs_hil
