#include "abs_hil/bcu_restarts.hpp"

namespace abs_hil {

bool fault_window_active(double start_s, double duration_s, double t_s, double dt_s) {
  const double t = t_s + 0.5 * dt_s;
  return t >= start_s && (duration_s <= 0.0 || t < start_s + duration_s);
}

BcuRestartSchedule::BcuRestartSchedule(const std::vector<BcuTaskFault>& faults, double dt_s) : dt_(dt_s) {
  for (const BcuTaskFault& f : faults) (f.hang ? hangs_ : restarts_).push_back(f);
  fired_.assign(restarts_.size(), false);
  reset_.assign(hangs_.size(), false);
}

void BcuRestartSchedule::begin_period(double t_s) {
  for (std::size_t i = 0; i < restarts_.size(); ++i) {
    if (!fired_[i] && fault_window_active(restarts_[i].start_s, restarts_[i].duration_s, t_s, dt_)) {
      fired_[i] = true;
      due_ = true;
    }
  }
  bool hang = false;
  std::size_t which = 0;
  for (std::size_t i = 0; i < hangs_.size(); ++i) {
    if (!reset_[i] && fault_window_active(hangs_[i].start_s, hangs_[i].duration_s, t_s, dt_)) {
      hang = true;
      which = i;
    }
  }
  if (!hang) {
    hung_ = false;
    hung_s_ = 0.0;
    return;
  }
  // a period begins without the last one's service: the counter runs on
  hung_s_ = hung_ ? hung_s_ + dt_ : dt_;
  hung_ = true;
  if (hung_s_ > kWatchdogTimeoutS) {
    // the counter ran out during the last period: the chip reset, the BCU
    // boots and runs this period (the reset ends the hang)
    reset_[which] = true;
    hung_ = false;
    hung_s_ = 0.0;
    due_ = true;
  }
}

bool BcuRestartSchedule::restart_bcu() {
  const bool r = due_;
  due_ = false;
  return r;
}

}  // namespace abs_hil
