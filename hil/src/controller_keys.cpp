// The one table of [controller] tuning keys (hil/include/abs_hil/controller_keys.hpp).
#include "abs_hil/controller_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

namespace abs_hil {

namespace {

template <typename T>
constexpr ParamField::Type field_type() {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, uint16_t> || std::is_same_v<T, bool>,
                "a [controller] key writes float, uint16_t (periods) or bool fields");
  if constexpr (std::is_same_v<T, float>) return ParamField::Type::f32;
  else if constexpr (std::is_same_v<T, uint16_t>) return ParamField::Type::periods_u16;
  else return ParamField::Type::flag;
}

// A field of abs_bcu_params_t by its path: a misspelt path does not compile.
#define ABS_PARAM(path)                                                                        \
  ParamField {                                                                                 \
    #path, offsetof(abs_bcu_params_t, path), sizeof(std::declval<abs_bcu_params_t&>().path),   \
        field_type<std::remove_reference_t<decltype(std::declval<abs_bcu_params_t&>().path)>>() \
  }

// Built on first use (a function-local static): other translation units' static
// initialisers (the scenario loader's key lists) read it.
std::vector<ControllerKey> make_keys() {
  return {
    // key, lo, hi, lo is one period, fields, fields under QLF, meaning
    {"c1", 1e-6, 1e4, false, {ABS_PARAM(blf.c1)}, {ABS_PARAM(qlf.c1)}, "slip loop gain (13)-(14)"},
    {"r1", 0, 1e7, false, {ABS_PARAM(blf.r1)}, {ABS_PARAM(qlf.r1)}, "d1 adaptation rate (15)"},
    {"d1_min", -1e4, 0, false, {ABS_PARAM(blf.d1_min), ABS_PARAM(qlf.d1_min)}, {}, "d1 projection bound (16)"},
    {"d1_max", 0, 1e4, false, {ABS_PARAM(blf.d1_max), ABS_PARAM(qlf.d1_max)}, {}, "d1 projection bound (16)"},
    {"csmc_c", 0, 1e3, false, {ABS_PARAM(csmc.c)}, {}, "CSMC integral weight (17)-(23)"},
    {"eps1", 1e-3, 1e5, false, {ABS_PARAM(csmc.eps1)}, {ABS_PARAM(bs.c2)}, "CSMC linear gain; QLF pressure gain"},
    {"eps2", 0, 1e9, false, {ABS_PARAM(csmc.eps2)}, {}, "CSMC switching gain"},
    {"phi", 1, 1e8, false, {ABS_PARAM(csmc.phi)}, {}, "CSMC boundary layer, Pa"},
    {"r2", 0, 1e6, false, {ABS_PARAM(csmc.r2)}, {ABS_PARAM(bs.r2)}, "d2 adaptation rate"},
    {"d2_min", -1e9, 0, false, {ABS_PARAM(csmc.d2_min), ABS_PARAM(bs.d2_min)}, {}, "d2 projection bound"},
    {"d2_max", 0, 1e9, false, {ABS_PARAM(csmc.d2_max), ABS_PARAM(bs.d2_max)}, {}, "d2 projection bound"},
    {"csmc_dx2d_tau", 0, 0.1, false, {ABS_PARAM(csmc.dx2d_tau)}, {}, "CSMC dx_2d/dt filter, s"},
    {"kp", 0, 1e10, false, {ABS_PARAM(pid.kp)}, {}, "PID comparison law"},
    {"ki", 0, 1e12, false, {ABS_PARAM(pid.ki)}, {}, "PID comparison law"},
    {"kd", 0, 1e9, false, {ABS_PARAM(pid.kd)}, {}, "PID comparison law"},
    {"pi_kp", 1e-3, 1e5, false, {ABS_PARAM(pi.kp)}, {}, "BLF + PI pressure loop"},
    {"pi_ki", 0, 1e7, false, {ABS_PARAM(pi.ki)}, {}, "BLF + PI pressure loop"},
    {"smc_k", 0, 1e9, false, {ABS_PARAM(smc.k)}, {}, "BSMC switching gain"},
    {"etm_zeta", 0, 2000, false, {ABS_PARAM(etm.zeta)}, {}, "fixed ETM threshold, rad/s (24)-(28)"},
    {"etm_theta", 0, 10, false, {ABS_PARAM(etm.theta)}, {}, "relative ETM threshold"},
    {"etm_gamma", 0, 2000, false, {ABS_PARAM(etm.gamma)}, {}, "relative ETM offset, rad/s"},
    {"heartbeat_s", 0, 60, true, {ABS_PARAM(etm.heartbeat_periods)}, {}, "bus heartbeat"},
    {"min_interval_s", 0, 1, true, {ABS_PARAM(etm.min_interval_periods)}, {}, "minimum frame interval"},
    {"onset_time_s", 0, 5, false, {ABS_PARAM(onset_time_s)}, {}, "brake-onset reference ramp"},
    {"handover_speed_mps", 1, 30, false, {ABS_PARAM(handover_speed_mps)}, {}, "low-speed hand-over"},
    {"escalate", 0, 1, false, {ABS_PARAM(escalate_reference)}, {}, "runway surprise escalation on (P7)"},
    {"escalate_d1_s", 1e-3, 10, false, {ABS_PARAM(escalate_d1_s)}, {}, "d1 saturation time before escalating"},
  };
}

#undef ABS_PARAM

uint16_t periods_of(double seconds, double dt) {
  double n = std::round(seconds / dt);
  return static_cast<uint16_t>(std::min(std::max(n, 1.0), 65535.0));
}

}  // namespace

const std::vector<ControllerKey>& controller_keys() {
  static const std::vector<ControllerKey> keys = make_keys();
  return keys;
}

const ControllerKey* find_controller_key(const std::string& key) {
  for (const ControllerKey& k : controller_keys())
    if (key == k.key) return &k;
  return nullptr;
}

void apply_controller_key(const ControllerKey& k, abs_bcu_params_t& p, double v, bool qlf, double dt_s) {
  auto* base = reinterpret_cast<unsigned char*>(&p);
  for (const ParamField& f : k.fields_for(qlf)) {
    switch (f.type) {
      case ParamField::Type::f32: {
        const float x = float(v);
        std::memcpy(base + f.offset, &x, sizeof x);
        break;
      }
      case ParamField::Type::periods_u16: {
        const uint16_t n = periods_of(v, dt_s);
        std::memcpy(base + f.offset, &n, sizeof n);
        break;
      }
      case ParamField::Type::flag: {
        const bool b = v >= 0.5;
        std::memcpy(base + f.offset, &b, sizeof b);
        break;
      }
    }
  }
}

}  // namespace abs_hil
