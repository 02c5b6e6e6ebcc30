#include "abs_hil/faults.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace abs_hil {

namespace {

bool is_sensor(const std::string& k) { return k.rfind("sensor_", 0) == 0; }
bool is_frame(const std::string& k) { return k.rfind("frame_", 0) == 0; }

// Raw resolution of each signal in its frame (docs/messages.md): raw = v * scale.
double raw_scale(const std::string& signal) {
  if (signal == "ground_speed") return 100.0;  // 0.01 m/s
  if (signal == "pressure") return 1.0 / 200.0;  // 200 Pa
  return 100.0;                                  // wheel speed, 0.01 rad/s
}

// The reading as its raw 16-bit field, bit `bit` flipped (level < 0) or forced to level.
double set_bit(double v, double scale, int bit, int level) {
  double raw = std::round(std::max(v, 0.0) * scale);
  raw = std::min(raw, 65535.0);
  const std::uint32_t m = 1u << static_cast<unsigned>(bit & 15);
  auto r = static_cast<std::uint32_t>(raw);
  r = level < 0 ? (r ^ m) : (level > 0 ? (r | m) : (r & ~m));
  return static_cast<double>(r & 0xFFFFu) / scale;
}

}  // namespace

FaultInjector::FaultInjector(const std::vector<FaultConfig>& faults, double dt_s, std::uint64_t seed)
    : faults_(faults),
      active_(faults.size(), false),
      was_active_(faults.size(), false),
      burst_bad_(faults.size(), false),
      frozen_(faults.size()),
      dt_(dt_s),
      rng_(seed * 0x9E3779B97F4A7C15ull + 0x5EEDull),
      restarts_(bcu_task_faults(faults), dt_s) {}

double FaultInjector::uniform01() {
  // splitmix64
  std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

double FaultInjector::gaussian() {
  const double u1 = 1.0 - uniform01();
  const double u2 = uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

double FaultInjector::first_start_s() const {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& f : faults_) t = std::min(t, f.start_s);
  return t;
}

void FaultInjector::begin_period(double t_s) {
  ++period_;
  t_ = t_s;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultConfig& f = faults_[i];
    was_active_[i] = active_[i];
    active_[i] = fault_active(f, t_s, dt_);
    if (f.kind == "frame_loss" && f.burst_enter > 0.0) {
      // the Gilbert-Elliott channel: good at the fault's onset, then a
      // two-state Markov chain stepped once a period
      if (!active_[i] || !was_active_[i]) burst_bad_[i] = false;
      else burst_bad_[i] = burst_bad_[i] ? !(uniform01() < f.burst_leave) : (uniform01() < f.burst_enter);
    }
  }
  restarts_.begin_period(t_s);
}

bool FaultInjector::restart_bcu() {
  const bool r = restarts_.restart_bcu();
  if (r) ++counts_.restarts;
  return r;
}

void FaultInjector::sensors(abs_plant::SensorReadings& r) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultConfig& f = faults_[i];
    if (!active_[i] || !is_sensor(f.kind)) continue;
    const bool onset = !was_active_[i];
    const int n = r.n_wheels;
    const bool wow = f.signal == "weight_on_wheels";
    const bool ground = f.signal == "ground_speed" || wow;  // one signal, not per wheel
    const int lo = ground ? 0 : (f.wheel < 0 ? 0 : f.wheel);
    const int hi = ground ? 1 : (f.wheel < 0 ? n : f.wheel + 1);
    if (f.signal == "emac_saturated" || f.signal == "emac_fault") {
      // an EMAC_FB status bit held at `value` (sensor_stuck only, scenario.cpp)
      for (int w = lo; w < hi && w < abs_plant::kMaxWheels; ++w) {
        const auto k = static_cast<std::size_t>(w);
        const bool set = f.value > 0.5;
        if (f.signal == "emac_saturated") r.motor_limited[k] = set;
        else if (set) r.emac_fault_on[k] = true;
        else r.emac_fault_off[k] = true;
        ++counts_.readings_changed;
      }
      continue;
    }
    for (int w = lo; w < hi && w < abs_plant::kMaxWheels; ++w) {
      const auto k = static_cast<std::size_t>(w);
      double* v = wow ? &r.weight_on_wheels
                      : ground ? &r.ground_speed_mps
                               : (f.signal == "pressure" ? &r.pressure_pa[k] : &r.wheel_speed_radps[k]);
      bool* valid = wow ? &r.weight_on_wheels_valid
                        : ground ? &r.ground_speed_valid
                                 : (f.signal == "pressure" ? &r.pressure_valid[k] : &r.wheel_speed_valid[k]);
      if (onset) frozen_[i][k] = *v;
      if (f.kind == "sensor_dropout") {
        if (uniform01() < f.probability) *valid = false;
      } else if (f.kind == "sensor_stuck") {
        // a freeze; with noise_std a frozen transducer or ADC with dither on it
        *v = f.has_value ? f.value : frozen_[i][k];
        if (f.noise_std > 0.0) *v = std::max(0.0, *v + f.noise_std * gaussian());
      } else if (f.kind == "sensor_noise") {
        *v = std::max(0.0, *v + f.noise_std * gaussian());
      } else if (f.kind == "sensor_bitflip") {
        *v = set_bit(*v, raw_scale(f.signal), f.bit, -1);
      } else if (f.kind == "sensor_stuck_bit") {
        *v = set_bit(*v, raw_scale(f.signal), f.bit, f.level);
      } else if (f.kind == "sensor_bias") {
        *v = std::max(0.0, *v + f.bias);
      } else if (f.kind == "sensor_gain") {
        *v = std::max(0.0, *v * f.gain);
      } else if (f.kind == "sensor_drift") {
        *v = std::max(0.0, *v + f.rate * std::max(0.0, t_ - f.start_s));
      }
      ++counts_.readings_changed;
    }
  }
}

bool FaultInjector::matches(const FaultConfig& f, const abs_can_frame_t& fr, bool to_bcu) const {
  const uint32_t id = fr.id;
  const bool rdu = id == ABS_ID_RDU_SENSOR_A || id == ABS_ID_RDU_SENSOR_B;
  const bool fb = id >= ABS_ID_EMAC_FB_BASE && id < ABS_ID_EMAC_FB_BASE + ABS_MAX_WHEELS;
  const bool dem = id == ABS_ID_PILOT_DEMAND;
  const bool cmd = id == ABS_ID_BCU_CMD_A || id == ABS_ID_BCU_CMD_B;
  const bool st = id == ABS_ID_BCU_STATUS;
  if (f.frame == "all") return true;
  // wheel >= 0: that EMAC's feedback, or the frames of that wheel's bank (RDU_SENSOR_A/B, BCU_CMD_A/B)
  const bool bank_b = id == ABS_ID_RDU_SENSOR_B || id == ABS_ID_BCU_CMD_B;
  const bool one = f.wheel < 0 || (fb ? id == ABS_ID_EMAC_FB_BASE + static_cast<uint32_t>(f.wheel)
                                      : bank_b == (f.wheel >= 2));
  if (!one) return false;
  if (to_bcu) return (f.frame == "rdu" && rdu) || (f.frame == "emac_fb" && fb) || (f.frame == "demand" && dem);
  return (f.frame == "cmd" && cmd) || (f.frame == "status" && st);
}

std::vector<abs_can_frame_t> FaultInjector::bus(const std::vector<abs_can_frame_t>& in, bool to_bcu,
                                                std::deque<Held>& q) {
  std::vector<abs_can_frame_t> out;
  std::vector<abs_can_frame_t> late;
  // frames held back that are due now
  for (auto it = q.begin(); it != q.end();) {
    if (it->release_period <= period_) {
      (it->after ? late : out).push_back(it->frame);
      it = q.erase(it);
    } else {
      ++it;
    }
  }
  for (const abs_can_frame_t& f0 : in) {
    abs_can_frame_t f = f0;
    bool keep = true, dup = false;
    for (std::size_t i = 0; i < faults_.size() && keep; ++i) {
      const FaultConfig& c = faults_[i];
      if (!active_[i] || !is_frame(c.kind) || !matches(c, f, to_bcu)) continue;
      if (c.kind == "frame_loss") {
        const bool channel_bad = c.burst_enter <= 0.0 || burst_bad_[i];
        if (channel_bad && uniform01() < c.probability) { keep = false; ++counts_.frames_dropped; }
      } else if (c.kind == "frame_duplicate") {
        if (uniform01() < c.probability) { dup = true; ++counts_.frames_duplicated; }
      } else if (c.kind == "frame_corrupt") {
        if (uniform01() < c.probability && f.dlc > 0) {
          const unsigned nbits = 8u * std::min<unsigned>(f.dlc, 8u);
          const unsigned b = static_cast<unsigned>(c.bit) % nbits;
          f.data[b / 8u] = static_cast<uint_least8_t>((f.data[b / 8u] ^ (1u << (b % 8u))) & 0xFFu);
          ++counts_.frames_corrupted;
        }
      } else if (c.kind == "frame_delay") {
        q.push_back(Held{period_ + static_cast<std::uint64_t>(c.delay_periods), false, f});
        ++counts_.frames_delayed;
        keep = false;
      } else if (c.kind == "frame_reorder") {
        if (uniform01() < c.probability) {
          q.push_back(Held{period_ + 1u, true, f});
          ++counts_.frames_reordered;
          keep = false;
        }
      }
    }
    if (keep) {
      // a delay is a queue, not a reorder: while frames of this ID delayed
      // before are still held, this one waits behind the last of them (at
      // the end of a frame_delay the held frames come out first, in order)
      std::uint64_t behind = 0;
      for (const Held& h : q)
        if (!h.after && h.frame.id == f.id) behind = std::max(behind, h.release_period);
      for (int copies = dup ? 2 : 1; copies > 0; --copies) {
        if (behind > period_) {
          q.push_back(Held{behind, false, f});
        } else {
          out.push_back(f);
        }
      }
    }
  }
  out.insert(out.end(), late.begin(), late.end());
  return out;
}

std::vector<abs_can_frame_t> FaultInjector::to_bcu(const std::vector<abs_can_frame_t>& frames) {
  return bus(frames, true, q_bcu_);
}

std::vector<abs_can_frame_t> FaultInjector::to_plant(const std::vector<abs_can_frame_t>& frames) {
  return bus(frames, false, q_plant_);
}

void FaultInjector::plant(abs_plant::Plant& p) {
  bool changed = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const std::string& k = faults_[i].kind;
    if (active_[i] != was_active_[i] && (k == "emac_saturation" || k == "actuator_stuck" || k == "runway_patch"))
      changed = true;
  }
  if (!changed) return;
  const int n = p.state().n_wheels;
  const double w_max = p.config().aircraft.w_max;
  std::array<double, abs_plant::kMaxWheels> lim;
  std::array<bool, abs_plant::kMaxWheels> stuck{};
  lim.fill(w_max);
  bool patch = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultConfig& f = faults_[i];
    if (!active_[i]) continue;
    for (int w = 0; w < n; ++w) {
      if (f.wheel >= 0 && f.wheel != w) continue;
      const auto k = static_cast<std::size_t>(w);
      if (f.kind == "emac_saturation") lim[k] = std::min(lim[k], f.fraction * w_max);
      if (f.kind == "actuator_stuck") stuck[k] = true;
    }
    if (f.kind == "runway_patch") {
      p.set_runway_patch(f.patch_from_m, f.patch_to_m, f.tyre);
      patch = true;
    }
  }
  for (int w = 0; w < n; ++w) {
    p.set_motor_limit(w, lim[static_cast<std::size_t>(w)]);
    p.set_actuator_stuck(w, stuck[static_cast<std::size_t>(w)]);
  }
  if (!patch) p.clear_runway_patch();
}

}  // namespace abs_hil
