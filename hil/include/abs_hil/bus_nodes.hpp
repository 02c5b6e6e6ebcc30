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

// What an EMAC does when command frames stop (docs/safety.md): it holds the
// last valid command for hold_periods after the last valid BCU_CMD frame, then
// ramps it linearly over ramp_periods to safe_radps (0: the screw stops, the
// brake pressure is held) and reports emac_fault in its feedback frames.
struct EmacFallback {
  int hold_periods = 50;
  int ramp_periods = 50;
  double safe_radps = 0.0;
};

class PlantNodes {
 public:
  explicit PlantNodes(int n_wheels, int demand_every_periods = 10);

  // Frames the plant side sends this period (RDU every period, EMAC feedback
  // every period, demand every demand_every periods). Values outside a
  // message's range are clipped to it (a real sensor saturates), and a
  // non-finite reading is not sent at all (the BCU sees the frame missing).
  std::vector<abs_can_frame_t> sensor_frames(const abs_plant::SensorReadings& r, bool weight_on_wheels);

  // A frame from the BCU: commands are decoded and held per EMAC. Returns the
  // decode status; frames not for the EMACs return ABS_MSG_ERR_ID.
  abs_msg_status_t receive(const abs_can_frame_t& f);

  // The command the EMAC applies this period (the held one, or the fallback).
  double held_command(int wheel) const;
  void set_fallback(const EmacFallback& f) { fallback_ = f; }
  const EmacFallback& fallback() const { return fallback_; }
  // Periods since the last valid command frame (0 in the period of one).
  uint32_t periods_since_command() const { return since_cmd_; }
  bool in_fallback() const { return seen_ && since_cmd_ > static_cast<uint32_t>(fallback_.hold_periods); }
  uint16_t last_echo() const { return last_echo_; }
  bool command_seen() const { return seen_; }
  // last BCU_STATUS received (wheel modes, faults)
  const abs_bcu_status_t& status() const { return status_; }
  bool status_seen() const { return status_seen_; }

  uint32_t rejected() const { return rejected_; }
  uint32_t counter_errors() const { return counter_errors_; }

 private:
  int n_;
  int demand_every_;
  uint32_t period_ = 0;
  uint16_t ctr_rdu_[2] = {0, 0};
  uint16_t ctr_fb_[4] = {0, 0, 0, 0};
  uint16_t ctr_demand_ = 0;
  std::array<double, 4> held_{};
  uint16_t last_echo_ = 0;
  bool seen_ = false;
  abs_e2e_rx_t rx_cmd_[2];
  std::array<uint16_t, 2> cmd_stamp_{};  // stamp of the last BCU_CMD applied, per bank (echoed in EMAC_FB)
  abs_e2e_rx_t rx_status_;
  abs_bcu_status_t status_{};
  bool status_seen_ = false;
  uint32_t rejected_ = 0;
  uint32_t counter_errors_ = 0;
  EmacFallback fallback_{};
  uint32_t since_cmd_ = 0;
};

// Worst-case bits (stuffing counted) of a frame on a classic CAN bus.
inline unsigned frame_bits(const abs_can_frame_t& f) { return abs_can_frame_bits_worst(f.dlc); }

}  // namespace abs_hil
