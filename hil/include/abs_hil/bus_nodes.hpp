// The plant-side bus nodes: the RDU (wheel and ground speed), the EMACs
// (pressure feedback, command reception with hold) and the cockpit (brake
// demand). Shared by abs-sim and the plant process so that both put exactly
// the same frames on the bus.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "abs_plant/plant.hpp"

extern "C" {
#include "abs/messages.h"
}

namespace abs_hil {

// The EMAC's own path from the pedal (docs/safety.md "The EMAC's side", the
// requirement the BCU relies on). Every EMAC hears PILOT_DEMAND from the
// cockpit itself and measures its own pressure. It follows the pedal instead
// of the BCU's motor-speed command
//   - while the last valid BCU_STATUS sets its follow_pedal bit (the BCU
//     declares the channel MANUAL) and BCU_CMD frames still come, and
//   - when no valid BCU_CMD has come for more than hold_periods (the BCU or its
//     link is lost; it reports emac_fault in its feedback frames then): for
//     the first pedal_delay_periods toward min(demand, its pressure when the
//     commands stopped), a lower pedal followed at once, then the demand,
// driving its pressure toward the target on a time constant of tau_s, at most
// full speed, and never above the demand (above it the screw only retracts).
// On its own pedal path the EMAC also releases a wheel that the RDU frames it
// hears (those that reach the BCU: PlantNodes::hear) report locked, R w below
// 0.3 V above 5 m/s, until R w is back to 0.8 V: the BCU's locked-wheel rule,
// kept where the BCU cannot act (its command link lost). Without RDU frames
// for 20 periods it cannot, and the pedal alone decides.
// Before that, a motor-speed command older than cmd_valid_periods (the ETM's
// heartbeat of 20 periods and a margin) is not applied any more: the screw
// stops and holds the pressure, so a lost link does not go on driving the
// screw blind (a wheel braked at its friction peak locked within 35 ms when
// the last command, an apply, was held for the 50 periods).
// Without a motor model (g2_pa_per_rad = 0) or a finite reading the screw stops.
struct EmacFallback {
  int cmd_valid_periods = 25;
  int hold_periods = 50;
  int pedal_delay_periods = 250;
  double tau_s = 0.010;
  double g2_pa_per_rad = 0.0;  // c_b L_0 / (2 pi): pressure per radian of motor travel
  double w_max_radps = 0.0;
  double wheel_radius_m = 0.0;  // 0: no locked-wheel release on the pedal path
};

class PlantNodes {
 public:
  explicit PlantNodes(int n_wheels, int demand_every_periods = 10);

  // Frames the plant side sends this period (RDU every period, EMAC feedback
  // every period, demand every demand_every periods). Values outside a
  // message's range are clipped to it (a real sensor saturates), and a
  // non-finite reading is not sent at all (the BCU sees the frame missing).
  std::vector<abs_can_frame_t> sensor_frames(const abs_plant::SensorReadings& r, bool weight_on_wheels);

  // The frames of this period as they reach the BCU: the EMACs hear the RDU's
  // wheel and ground speeds among them (the pedal path's locked-wheel release).
  void hear(const std::vector<abs_can_frame_t>& frames);

  // A frame from the BCU: commands are decoded and held per EMAC. Returns the
  // decode status; frames not for the EMACs return ABS_MSG_ERR_ID.
  abs_msg_status_t receive(const abs_can_frame_t& f);

  // The command the EMAC applies this period: the held one, or its own
  // pedal path's (EmacFallback).
  double held_command(int wheel) const;
  void set_fallback(const EmacFallback& f) { fallback_ = f; }
  const EmacFallback& fallback() const { return fallback_; }
  // No valid command for more than cmd_valid_periods: the held one is not applied.
  bool command_expired() const { return since_cmd_ > static_cast<uint32_t>(fallback_.cmd_valid_periods); }
  // No valid command for more than hold_periods (the BCU or its link lost).
  bool in_fallback() const { return since_cmd_ > static_cast<uint32_t>(fallback_.hold_periods); }
  // The EMAC of this wheel follows the pedal this period (in_fallback, or the
  // BCU's follow_pedal bit).
  // (P10 judges these periods; not while the pedal path releases a locked wheel.)
  bool follows_pedal(int wheel) const {
    return on_pedal_path(wheel) && !lock_release_[static_cast<std::size_t>(wheel)];
  }
  bool command_seen() const { return seen_; }
  // last BCU_STATUS received (wheel modes, faults)
  const abs_bcu_status_t& status() const { return status_; }
  bool status_seen() const { return status_seen_; }
  // Periods since the last valid BCU_STATUS (the cockpit's "BCU silent").
  uint32_t status_age() const { return since_status_; }

 private:
  // on the pedal's path this period: in fallback past the pedal delay, or told so by the BCU
  bool on_pedal_path(int wheel) const {
    return (in_fallback() && since_cmd_ > static_cast<uint32_t>(fallback_.hold_periods + fallback_.pedal_delay_periods)) ||
           (!in_fallback() && seen_ && follow_[static_cast<std::size_t>(wheel)]);
  }

  int n_;
  int demand_every_;
  uint32_t period_ = 0;
  uint16_t ctr_rdu_[2] = {0, 0};
  uint16_t ctr_fb_[4] = {0, 0, 0, 0};
  uint16_t ctr_demand_ = 0;
  std::array<double, 4> held_{};
  std::array<bool, 4> follow_{};       // follow_pedal bit of the last valid BCU_STATUS, per wheel
  std::array<double, 4> emac_p_{};     // each EMAC's own pressure reading (NaN: none)
  double pedal_pa_ = 0.0;              // the demand the EMACs last heard from the cockpit
  std::array<double, 4> entry_p_{};    // each EMAC's pressure when the commands stopped
  std::array<bool, 4> lock_release_{}; // the pedal path releases a wheel the RDU shows locked
  std::array<uint32_t, 2> rdu_age_{{1000u, 1000u}};  // periods since an RDU frame was heard, per bank
  bool seen_ = false;
  abs_e2e_rx_t rx_cmd_[2];
  std::array<uint16_t, 2> cmd_stamp_{};  // stamp of the last BCU_CMD applied, per bank (echoed in EMAC_FB)
  uint16_t cockpit_echo_ = 0;  // stamp of the last BCU_CMD the cockpit heard (echoed in PILOT_DEMAND)
  abs_e2e_rx_t rx_status_;
  abs_bcu_status_t status_{};
  bool status_seen_ = false;
  EmacFallback fallback_{};
  uint32_t since_cmd_ = 0;
  uint32_t since_status_ = 0;
};

// Worst-case bits (stuffing counted) of a frame on a classic CAN bus.
inline unsigned frame_bits(const abs_can_frame_t& f) { return abs_can_frame_bits_worst(f.dlc); }

}  // namespace abs_hil
