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

  double held_command(int wheel) const { return held_[wheel]; }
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
  abs_e2e_rx_t rx_status_;
  abs_bcu_status_t status_{};
  bool status_seen_ = false;
  uint32_t rejected_ = 0;
  uint32_t counter_errors_ = 0;
};

// Worst-case bits (stuffing counted) of a frame on a classic CAN bus.
inline unsigned frame_bits(const abs_can_frame_t& f) { return abs_can_frame_bits_worst(f.dlc); }

}  // namespace abs_hil
