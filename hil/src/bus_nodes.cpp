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
    // a reading the RDU has lost is flagged invalid (sent as 0) in a frame
    // that stays alive: one sensor's loss is not the RDU's
    abs_rdu_sensor_t m{};
    m.ground_invalid = !(r.ground_speed_valid && std::isfinite(r.ground_speed_mps));
    for (int k = 0; k < 2; ++k) {
      int w = 2 * b + k;
      double ws = (w < n_) ? r.wheel_speed_radps[w] : 0.0;
      m.wheel_invalid[k] = w < n_ && (!r.wheel_speed_valid[w] || !std::isfinite(ws));
      m.wheel_speed_radps[k] = m.wheel_invalid[k] ? 0.0f : static_cast<float>(clip(ws, 0.0, 600.0));
    }
    m.ground_speed_mps = m.ground_invalid ? 0.0f : static_cast<float>(clip(r.ground_speed_mps, 0.0, 150.0));
    m.weight_on_wheels = wow;
    abs_can_frame_t f;
    if (abs_encode_rdu_sensor(&m, static_cast<uint16_t>(b), ctr_rdu_[b], &f) == ABS_MSG_OK) {
      ctr_rdu_[b] = static_cast<uint16_t>((ctr_rdu_[b] + 1u) & 0xFu);
      out.push_back(f);
    }
  }
  for (int w = 0; w < n_; ++w) {
    emac_p_[static_cast<std::size_t>(w)] = r.pressure_valid[w] ? r.pressure_pa[w] : std::nan("");
    if (!r.pressure_valid[w] || !std::isfinite(r.pressure_pa[w])) continue;
    // the stamp of the last BCU_CMD of this wheel's bank the EMAC applied (the BCU's round trip)
    const bool fault = r.emac_fault_on[w] || (in_fallback() && !r.emac_fault_off[w]);
    abs_emac_fb_t m{static_cast<float>(clip(r.pressure_pa[w], 0.0, 12.0e6)), fault, r.motor_limited[w],
                    cmd_stamp_[static_cast<std::size_t>(w / 2)]};
    abs_can_frame_t f;
    if (abs_encode_emac_fb(&m, static_cast<uint16_t>(w), ctr_fb_[w], &f) == ABS_MSG_OK) {
      ctr_fb_[w] = static_cast<uint16_t>((ctr_fb_[w] + 1u) & 0xFu);
      out.push_back(f);
    }
  }
  if (period_ % static_cast<uint32_t>(demand_every_) == 0u && std::isfinite(r.brake_demand_pa)) {
    // the cockpit echoes the stamp of the last BCU_CMD it heard (the BCU's measure of the demand's age)
    abs_pilot_demand_t m{static_cast<float>(clip(r.brake_demand_pa, 0.0, 12.0e6)), false, seen_, cockpit_echo_};
    pedal_pa_ = m.demand_pa;  // the EMACs hear the cockpit's frame too
    abs_can_frame_t f;
    if (abs_encode_pilot_demand(&m, ctr_demand_, &f) == ABS_MSG_OK) {
      ctr_demand_ = static_cast<uint16_t>((ctr_demand_ + 1u) & 0xFu);
      out.push_back(f);
    }
  }
  ++period_;
  if (since_cmd_ < 0xFFFFFFFFu) ++since_cmd_;
  if (since_status_ < 0xFFFFFFFFu) ++since_status_;
  if (since_cmd_ == static_cast<uint32_t>(fallback_.hold_periods) + 1u) entry_p_ = emac_p_;
  return out;
}

void PlantNodes::hear(const std::vector<abs_can_frame_t>& frames) {
  for (auto& a : rdu_age_) a = a < 1000u ? a + 1u : a;
  for (const abs_can_frame_t& f : frames) {
    if (f.id != ABS_ID_RDU_SENSOR_A && f.id != ABS_ID_RDU_SENSOR_B) continue;
    const uint16_t bank = f.id == ABS_ID_RDU_SENSOR_A ? 0u : 1u;
    abs_rdu_sensor_t m;
    uint16_t ctr;
    if (abs_decode_rdu_sensor(&f, bank, &m, &ctr) != ABS_MSG_OK) continue;
    rdu_age_[bank] = 0u;
    const double v = m.ground_speed_mps;
    for (int k = 0; k < 2; ++k) {
      const int w = 2 * bank + k;
      if (w >= n_) continue;
      bool& rel = lock_release_[static_cast<std::size_t>(w)];
      if (m.wheel_invalid[k] || m.ground_invalid) {
        rel = false;  // no lock to see without both readings
        continue;
      }
      const double rim = fallback_.wheel_radius_m * m.wheel_speed_radps[k];
      rel = fallback_.wheel_radius_m > 0.0 && (rel ? rim < 0.8 * v : (v > 5.0 && rim < 0.3 * v));
    }
  }
  for (int w = 0; w < n_; ++w)
    if (rdu_age_[static_cast<std::size_t>(w / 2)] > 20u) lock_release_[static_cast<std::size_t>(w)] = false;
}

double PlantNodes::held_command(int wheel) const {
  const auto k = static_cast<std::size_t>(wheel);
  const bool delayed = in_fallback() && !on_pedal_path(wheel);  // commands lost, the pedal not yet taken up
  if (!on_pedal_path(wheel) && !delayed) return command_expired() ? 0.0 : held_[k];
  const double p = emac_p_[k];
  const EmacFallback& f = fallback_;
  if (!(f.g2_pa_per_rad > 0.0) || !(f.tau_s > 0.0) || !std::isfinite(p)) return 0.0;  // screw stopped
  double target = delayed && std::isfinite(entry_p_[k]) ? std::min(pedal_pa_, entry_p_[k]) : pedal_pa_;
  if (lock_release_[k]) target = 0.0;  // the RDU shows this wheel locked
  return clip((target - p) / (f.g2_pa_per_rad * f.tau_s), -f.w_max_radps, f.w_max_radps);
}

abs_msg_status_t PlantNodes::receive(const abs_can_frame_t& f) {
  uint16_t ctr = 0;
  if (f.id == ABS_ID_BCU_CMD_A || f.id == ABS_ID_BCU_CMD_B) {
    uint16_t bank = (f.id == ABS_ID_BCU_CMD_A) ? 0u : 1u;
    abs_bcu_cmd_t c;
    abs_msg_status_t st = abs_decode_bcu_cmd(&f, bank, &c, &ctr);
    if (st != ABS_MSG_OK) return st;
    abs_msg_status_t cs = abs_e2e_rx_check(&rx_cmd_[bank], ctr);
    if (cs == ABS_MSG_ERR_REPEAT) return cs;  // a repeat is not applied; a counter jump is (E2E)
    for (int k = 0; k < 2; ++k) {
      int w = 2 * bank + k;
      if (w < n_) held_[w] = c.motor_speed_radps[k];
    }
    cmd_stamp_[bank] = c.stamp;
    cockpit_echo_ = c.stamp;
    seen_ = true;
    since_cmd_ = 0;
    return ABS_MSG_OK;
  }
  if (f.id == ABS_ID_BCU_STATUS) {
    abs_bcu_status_t s;
    abs_msg_status_t st = abs_decode_bcu_status(&f, &s, &ctr);
    if (st != ABS_MSG_OK) return st;
    abs_msg_status_t cs = abs_e2e_rx_check(&rx_status_, ctr);
    if (cs == ABS_MSG_ERR_REPEAT) return cs;  // a repeat is not applied; a counter jump is (E2E)
    status_ = s;
    status_seen_ = true;
    since_status_ = 0;
    for (int w = 0; w < n_ && w < 4; ++w) follow_[static_cast<std::size_t>(w)] = (s.follow_pedal & (1u << w)) != 0u;
    return ABS_MSG_OK;
  }
  return ABS_MSG_ERR_ID;
}

}  // namespace abs_hil
