#include "abs_hil/bus_nodes.hpp"

#include <algorithm>
#include <cmath>

namespace abs_hil {

namespace {
double clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }
}  // namespace

PlantNodes::PlantNodes(int n_wheels, int demand_every_periods)
    : n_(n_wheels), demand_every_(std::max(1, demand_every_periods)) {
  for (auto& rx : rx_cmd_) abs_e2e_rx_init(&rx, 1);
  abs_e2e_rx_init(&rx_status_, 1);
}

std::vector<abs_can_frame_t> PlantNodes::sensor_frames(const abs_plant::SensorReadings& r, bool wow) {
  std::vector<abs_can_frame_t> out;
  out.reserve(8);
  const int banks = (n_ + 1) / 2;
  for (int b = 0; b < banks; ++b) {
    abs_rdu_sensor_t m{};
    bool ok = r.ground_speed_valid && std::isfinite(r.ground_speed_mps);
    for (int k = 0; k < 2; ++k) {
      int w = 2 * b + k;
      double ws = (w < n_) ? r.wheel_speed_radps[w] : 0.0;
      if (w < n_ && (!r.wheel_speed_valid[w] || !std::isfinite(ws))) ok = false;
      m.wheel_speed_radps[k] = static_cast<float>(clip(ws, 0.0, 600.0));
    }
    m.ground_speed_mps = static_cast<float>(clip(r.ground_speed_mps, 0.0, 150.0));
    m.weight_on_wheels = wow;
    abs_can_frame_t f;
    if (ok && abs_encode_rdu_sensor(&m, static_cast<uint16_t>(b), ctr_rdu_[b], &f) == ABS_MSG_OK) {
      ctr_rdu_[b] = static_cast<uint16_t>((ctr_rdu_[b] + 1u) & 0xFu);
      out.push_back(f);
    }
  }
  for (int w = 0; w < n_; ++w) {
    if (!r.pressure_valid[w] || !std::isfinite(r.pressure_pa[w])) continue;
    // the stamp of the last BCU_CMD of this wheel's bank the EMAC applied (the BCU's round trip)
    abs_emac_fb_t m{static_cast<float>(clip(r.pressure_pa[w], 0.0, 12.0e6)), in_fallback(), r.motor_limited[w],
                    cmd_stamp_[static_cast<std::size_t>(w / 2)]};
    abs_can_frame_t f;
    if (abs_encode_emac_fb(&m, static_cast<uint16_t>(w), ctr_fb_[w], &f) == ABS_MSG_OK) {
      ctr_fb_[w] = static_cast<uint16_t>((ctr_fb_[w] + 1u) & 0xFu);
      out.push_back(f);
    }
  }
  if (period_ % static_cast<uint32_t>(demand_every_) == 0u && std::isfinite(r.brake_demand_pa)) {
    abs_pilot_demand_t m{static_cast<float>(clip(r.brake_demand_pa, 0.0, 12.0e6)), false};
    abs_can_frame_t f;
    if (abs_encode_pilot_demand(&m, ctr_demand_, &f) == ABS_MSG_OK) {
      ctr_demand_ = static_cast<uint16_t>((ctr_demand_ + 1u) & 0xFu);
      out.push_back(f);
    }
  }
  ++period_;
  if (since_cmd_ < 0xFFFFFFFFu) ++since_cmd_;
  return out;
}

double PlantNodes::held_command(int wheel) const {
  const double h = held_[static_cast<std::size_t>(wheel)];
  if (!seen_ || since_cmd_ <= static_cast<uint32_t>(fallback_.hold_periods)) return h;
  const double f = fallback_.ramp_periods > 0
                       ? std::min(1.0, double(since_cmd_ - static_cast<uint32_t>(fallback_.hold_periods)) /
                                           double(fallback_.ramp_periods))
                       : 1.0;
  return h + (fallback_.safe_radps - h) * f;
}

abs_msg_status_t PlantNodes::receive(const abs_can_frame_t& f) {
  uint16_t ctr = 0;
  if (f.id == ABS_ID_BCU_CMD_A || f.id == ABS_ID_BCU_CMD_B) {
    uint16_t bank = (f.id == ABS_ID_BCU_CMD_A) ? 0u : 1u;
    abs_bcu_cmd_t c;
    abs_msg_status_t st = abs_decode_bcu_cmd(&f, bank, &c, &ctr);
    if (st != ABS_MSG_OK) { ++rejected_; return st; }
    abs_msg_status_t cs = abs_e2e_rx_check(&rx_cmd_[bank], ctr);
    if (cs == ABS_MSG_ERR_REPEAT) { ++counter_errors_; return cs; }
    if (cs == ABS_MSG_ERR_COUNTER) ++counter_errors_;
    for (int k = 0; k < 2; ++k) {
      int w = 2 * bank + k;
      if (w < n_) held_[w] = c.motor_speed_radps[k];
    }
    last_echo_ = c.echo;
    cmd_stamp_[bank] = c.stamp;
    seen_ = true;
    since_cmd_ = 0;
    return ABS_MSG_OK;
  }
  if (f.id == ABS_ID_BCU_STATUS) {
    abs_bcu_status_t s;
    abs_msg_status_t st = abs_decode_bcu_status(&f, &s, &ctr);
    if (st != ABS_MSG_OK) { ++rejected_; return st; }
    abs_msg_status_t cs = abs_e2e_rx_check(&rx_status_, ctr);
    if (cs == ABS_MSG_ERR_REPEAT) { ++counter_errors_; return cs; }
    if (cs == ABS_MSG_ERR_COUNTER) ++counter_errors_;
    status_ = s;
    status_seen_ = true;
    return ABS_MSG_OK;
  }
  return ABS_MSG_ERR_ID;
}

}  // namespace abs_hil
