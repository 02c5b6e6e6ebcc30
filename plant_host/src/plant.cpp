#include "abs_plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace abs_plant {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

LoadSolution solve_loads(const AircraftParams& p, double V, double mu_sum) {
  LoadSolution L;
  const double q = 0.5 * p.rho * V * V;
  L.lift = p.cy * p.sy * q;
  L.drag = p.cx * p.sx * q;
  L.thrust = p.ti + p.kt * V;
  const double W = p.mass * p.g - L.lift;  // weight left on the wheels
  if (W <= 0.0) return L;                  // airborne: no loads
  const double n = static_cast<double>(p.n_wheels);
  // Eliminating N_n = W - n N_m from the pitch balance of eq. (1):
  //   N_m [n (a + b - mu_r hc) + hc mu_sum] = W (b - mu_r hc) - T_0 ht
  const double denom = n * (p.a + p.b - p.mu_r * p.hc) + p.hc * mu_sum;
  if (denom <= 1e-9) {
    L.N_m = W / n;
    return L;
  }
  L.N_m = (W * (p.b - p.mu_r * p.hc) - L.thrust * p.ht) / denom;
  L.N_n = W - n * L.N_m;
  if (L.N_n < 0.0) {  // nose lifts off: the mains carry what is left
    L.N_n = 0.0;
    L.N_m = W / n;
  } else if (L.N_m < 0.0) {  // mains unloaded: the nose carries it
    L.N_m = 0.0;
    L.N_n = W;
  }
  return L;
}

// State vector layout: [V, s, w_0..w_{n-1}, x_0.., w_act_0.., E_friction, E_drag, E_rolling, E_thrust]
struct Plant::Aux {
  int segment = 0;
  LoadSolution loads;
  double dV = 0.0;
  double F_n = 0.0;
  std::array<double, kMaxWheels> slip{}, mu{}, F_f{}, dw{}, xdot{};
};

Plant::Plant(const PlantConfig& config) : config_(config), p_(config.aircraft), n_(config.aircraft.n_wheels) {
  if (n_ < 1 || n_ > kMaxWheels) throw std::invalid_argument("abs_plant::Plant: n_wheels must be in [1, 4]");
  if (config_.runway.empty()) throw std::invalid_argument("abs_plant::Plant: the scenario has no runway segment");
  p_.x_max = p_.p_max / p_.cb;
  // Multiplications instead of divisions in the derivative (it runs 16+ times a period).
  inv_mass_ = 1.0 / p_.mass;
  inv_inertia_ = 1.0 / p_.wheel_inertia;
  inv_tau_m_ = 1.0 / p_.tau_m;
  screw_lead_ = p_.l0 / kTwoPi;
  for (const auto& seg : config_.runway) {
    seg.tyre.validate();
    segments_.push_back(Segment{seg.from_m, seg.tyre});
    max_slope_ = std::max(max_slope_, seg.tyre.max_slope());
  }
  reset();
}

void Plant::reset() {
  const int n = n_;
  demand_limit_pa_ = 1e300;
  y_.setZero(6 + 3 * n);
  y_[0] = config_.v0;
  for (int i = 0; i < n; ++i) y_[2 + i] = config_.v0 / p_.wheel_radius;  // free rolling
  cmd_.fill(0.0);
  w_lim_.fill(p_.w_max);
  stuck_.fill(false);
  patch_on_ = false;
  rejected_commands_ = 0;
  state_ = PlantState{};
  state_.n_wheels = n;
  fill_state();

  // Sensors: a fresh RNG stream and a history as if the aircraft had been in
  // this state for ever.
  std::uint64_t seed = config_.sensors.seed;
  for (auto& word : rng_) word = splitmix64(seed);
  have_spare_ = false;
  spare_ = 0.0;
  head_ = 0;
  record_sensor_sample();
  for (auto& sample : history_) sample = history_[head_];
  last_ = SensorReadings{};
}

void Plant::set_motor_command(int wheel, double w_m_radps) {
  if (wheel < 0 || wheel >= n_)
    throw std::out_of_range("abs_plant::Plant::set_motor_command: wheel " + std::to_string(wheel) +
                            " outside [0, " + std::to_string(n_ - 1) + "]");
  if (!std::isfinite(w_m_radps)) {
    ++rejected_commands_;  // the EMAC drops the frame and holds the last command
    return;
  }
  cmd_[static_cast<std::size_t>(wheel)] = w_m_radps;
}

void Plant::set_motor_limit(int wheel, double w_max_radps) {
  if (wheel < 0 || wheel >= n_ || !(w_max_radps >= 0.0))
    throw std::out_of_range("abs_plant::Plant::set_motor_limit: bad wheel or limit");
  w_lim_[static_cast<std::size_t>(wheel)] = std::min(w_max_radps, p_.w_max);
}

void Plant::set_actuator_stuck(int wheel, bool stuck) {
  if (wheel < 0 || wheel >= n_) throw std::out_of_range("abs_plant::Plant::set_actuator_stuck: bad wheel");
  stuck_[static_cast<std::size_t>(wheel)] = stuck;
}

void Plant::set_runway_patch(double from_m, double to_m, const TyreModel& tyre) {
  tyre.validate();
  patch_on_ = true;
  patch_from_ = from_m;
  patch_to_ = to_m;
  patch_tyre_ = tyre;
  max_slope_ = std::max(max_slope_, tyre.max_slope());
}

void Plant::clear_runway_patch() { patch_on_ = false; }

void Plant::set_demand_limit(double pa) {
  demand_limit_pa_ = pa;
  state_.demand_pa = std::min(pilot_demand(config_.pilot, state_.t), demand_limit_pa_);
}

int Plant::segment_index(double s) const {
  int i = 0;
  const int last = static_cast<int>(segments_.size()) - 1;
  while (i < last && s >= segments_[static_cast<std::size_t>(i + 1)].from_m) ++i;
  return i;
}

void Plant::derivatives(const StateVector& y, StateVector& dy, Aux* aux) const {
  const int n = n_;
  const int iw = 2, ix = 2 + n, ia = 2 + 2 * n, ie = 2 + 3 * n;
  const double V = y[0];
  const int seg = segment_index(y[1]);
  const bool on_patch = patch_on_ && y[1] >= patch_from_ && y[1] < patch_to_;
  const TyreModel& tyre = on_patch ? patch_tyre_ : segments_[static_cast<std::size_t>(seg)].tyre;
  const double R = p_.wheel_radius;
  const double inv_denom = 1.0 / std::max(V, kSlipSpeedEps);

  std::array<double, kMaxWheels> slip{}, mu{};
  double mu_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    slip[i] = (V - R * y[iw + i]) * inv_denom;  // eq. (5), valid to standstill
    mu[i] = tyre.mu(slip[i]);
    mu_sum += mu[i];
  }
  const LoadSolution L = solve_loads(p_, V, mu_sum);
  const double F_n = p_.mu_r * L.N_n;
  const double F_sum = mu_sum * L.N_m;

  double dV = -(L.drag + F_sum + F_n - L.thrust) * inv_mass_;  // eq. (1)
  if (V <= 0.0 && dV < 0.0) dV = 0.0;                         // the aircraft does not roll backwards
  dy[0] = dV;
  dy[1] = V;

  for (int i = 0; i < n; ++i) {
    const double w_lim = w_lim_[static_cast<std::size_t>(i)];
    const double w = y[iw + i];
    const double x = y[ix + i];
    const double wa = y[ia + i];
    const double F_f = mu[i] * L.N_m;                                  // eq. (6)
    const double P = p_.cb * std::clamp(x, 0.0, p_.x_max);             // eq. (8)
    const double torque = F_f * R - p_.wheel_damping * w - p_.kb * P;  // eq. (3)-(4)
    // The brake is friction: it can hold the wheel at rest but never drive it backwards.
    const double dw = (w <= 0.0 && torque < 0.0) ? 0.0 : torque * inv_inertia_;
    const double cmd = std::clamp(cmd_[static_cast<std::size_t>(i)], -w_lim, w_lim);
    double xdot = stuck_[static_cast<std::size_t>(i)] ? 0.0 : screw_lead_ * wa;  // eq. (9)
    if ((x >= p_.x_max && xdot > 0.0) || (x <= 0.0 && xdot < 0.0)) xdot = 0.0;  // end stops
    dy[iw + i] = dw;
    dy[ix + i] = xdot;
    dy[ia + i] = (cmd - wa) * inv_tau_m_;  // EMAC speed loop, first-order lag
    if (aux) {
      aux->slip[i] = slip[i];
      aux->mu[i] = mu[i];
      aux->F_f[i] = F_f;
      aux->dw[i] = dw;
      aux->xdot[i] = xdot;
    }
  }
  dy[ie + 0] = F_sum * V;
  dy[ie + 1] = L.drag * V;
  dy[ie + 2] = F_n * V;
  dy[ie + 3] = L.thrust * V;

  if (aux) {
    aux->segment = seg;
    aux->loads = L;
    aux->dV = dV;
    aux->F_n = F_n;
  }
}

void Plant::enforce_limits(StateVector& y) const {
  const int n = n_;
  if (y[0] < 0.0) y[0] = 0.0;
  for (int i = 0; i < n; ++i) {
    double& w = y[2 + i];
    double& x = y[2 + n + i];
    double& wa = y[2 + 2 * n + i];
    if (w < 0.0) w = 0.0;
    // Once the EMAC has settled, snap w_act onto the command: the lag would
    // otherwise decay into subnormal numbers, which are very slow to compute with.
    const double lim = w_lim_[static_cast<std::size_t>(i)];
    const double cmd = std::clamp(cmd_[static_cast<std::size_t>(i)], -lim, lim);
    if (std::fabs(wa - cmd) < 1e-9) wa = cmd;
    // At an end stop the screw, and with it the motor, is blocked.
    if (x >= p_.x_max) {
      x = p_.x_max;
      if (wa > 0.0) wa = 0.0;
    } else if (x <= 0.0) {
      x = 0.0;
      if (wa < 0.0) wa = 0.0;
    }
  }
}

int Plant::substeps_for(double dt_s) const {
  // Linearised wheel-slip eigenvalue R^2 N_m mu'(lambda) / (J V) (plus the
  // bearing damping), bounded with the steepest slope of any runway segment;
  // the EMAC lag 1/tau_m is the other fast mode. RK4 is stable to |h lambda|
  // about 2.8; the rule keeps |h lambda| <= 2.
  double N_m = 0.0;
  for (int i = 0; i < n_; ++i) N_m = std::max(N_m, state_.wheel[static_cast<std::size_t>(i)].N_m);
  const double R = p_.wheel_radius;
  const double wheel = R * R * N_m * max_slope_ / (p_.wheel_inertia * std::max(state_.V, kSlipSpeedEps)) +
                       p_.wheel_damping / p_.wheel_inertia;
  const double stiffness = std::max(wheel, 1.0 / p_.tau_m);
  const double needed = std::ceil(dt_s * stiffness / 2.0);
  int n = config_.simulation.substeps;
  if (needed > n) n = needed >= kMaxSubsteps ? kMaxSubsteps : static_cast<int>(needed);
  return std::clamp(n, 1, kMaxSubsteps);
}

void Plant::step(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("abs_plant::Plant::step: dt must be > 0");
  const int n = substeps_for(dt_s);
  const double h = dt_s / n;
  const Eigen::Index size = y_.size();
  StateVector k1(size), k2(size), k3(size), k4(size), tmp(size);
  for (int j = 0; j < n; ++j) {
    derivatives(y_, k1, nullptr);
    tmp = y_ + (0.5 * h) * k1;
    derivatives(tmp, k2, nullptr);
    tmp = y_ + (0.5 * h) * k2;
    derivatives(tmp, k3, nullptr);
    tmp = y_ + h * k3;
    derivatives(tmp, k4, nullptr);
    y_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    enforce_limits(y_);
  }
  state_.t += dt_s;
  state_.substeps_last = n;
  fill_state();
  record_sensor_sample();
}

void Plant::fill_state() {
  const int n = n_;
  StateVector dy(y_.size());
  Aux aux;
  derivatives(y_, dy, &aux);
  const double V = y_[0];
  const double R = p_.wheel_radius;
  state_.V = V;
  state_.s = y_[1];
  state_.ax = aux.dV;
  state_.N_n = aux.loads.N_n;
  state_.F_n = aux.F_n;
  state_.lift = aux.loads.lift;
  state_.drag = aux.loads.drag;
  state_.thrust = aux.loads.thrust;
  state_.segment = aux.segment;
  state_.demand_pa = std::min(pilot_demand(config_.pilot, state_.t), demand_limit_pa_);
  for (int i = 0; i < n; ++i) {
    WheelState& ws = state_.wheel[static_cast<std::size_t>(i)];
    ws.w = y_[2 + i];
    ws.x = y_[2 + n + i];
    ws.P = p_.cb * ws.x;
    ws.w_act = y_[2 + 2 * n + i];
    ws.w_cmd = cmd_[static_cast<std::size_t>(i)];
    ws.N_m = aux.loads.N_m;
    ws.slip = aux.slip[i];
    ws.mu = aux.mu[i];
    ws.F_f = aux.F_f[i];
    ws.P_dot = p_.cb * aux.xdot[i];
    const double dw = aux.dw[i];
    ws.lambda_dot = V > kSlipSpeedEps ? (R * ws.w * aux.dV - R * dw * V) / (V * V)
                                      : (aux.dV - R * dw) / kSlipSpeedEps;
  }
  const int ie = 2 + 3 * n;
  state_.work_friction = y_[ie + 0];
  state_.work_drag = y_[ie + 1];
  state_.work_rolling = y_[ie + 2];
  state_.work_thrust = y_[ie + 3];
  state_.kinetic_energy = 0.5 * p_.mass * V * V;
}

void Plant::record_sensor_sample() {
  head_ = (head_ + 1) % kRing;
  Sample& s = history_[static_cast<std::size_t>(head_)];
  for (int i = 0; i < kMaxWheels; ++i) {
    s.w[static_cast<std::size_t>(i)] = state_.wheel[static_cast<std::size_t>(i)].w;
    s.P[static_cast<std::size_t>(i)] = state_.wheel[static_cast<std::size_t>(i)].P;
  }
  s.V = state_.V;
  s.ax = state_.ax;
}

double Plant::uniform01() {
  // xoshiro256**
  const std::uint64_t result = rotl(rng_[1] * 5, 7) * 9;
  const std::uint64_t t = rng_[1] << 17;
  rng_[2] ^= rng_[0];
  rng_[3] ^= rng_[1];
  rng_[1] ^= rng_[2];
  rng_[0] ^= rng_[3];
  rng_[2] ^= t;
  rng_[3] = rotl(rng_[3], 45);
  return static_cast<double>(result >> 11) * 0x1.0p-53;
}

double Plant::gaussian() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  const double u1 = 1.0 - uniform01();  // (0, 1]
  const double u2 = uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  have_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

SensorReadings Plant::measure() {
  const SensorConfig& cfg = config_.sensors;
  auto delayed = [&](const SensorChannelConfig& c) -> const Sample& {
    const int d = std::clamp(c.delay_periods, 0, kRing - 1);
    return history_[static_cast<std::size_t>((head_ - d + kRing) % kRing)];
  };
  // Noise, then quantisation, then dropout (an invalid reading repeats the last one).
  auto apply = [&](const SensorChannelConfig& c, double v, double last, bool non_negative, bool& valid) {
    if (c.noise_std > 0.0) v += c.noise_std * gaussian();
    if (non_negative && v < 0.0) v = 0.0;  // speed pick-ups measure magnitude
    if (c.quant_step > 0.0) v = c.quant_step * std::round(v / c.quant_step);
    valid = true;
    if (c.dropout > 0.0 && uniform01() < c.dropout) {
      valid = false;
      v = last;
    }
    return v;
  };

  SensorReadings r;
  r.t = state_.t;
  r.n_wheels = n_;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    r.wheel_speed_radps[k] = apply(cfg.wheel_speed, delayed(cfg.wheel_speed).w[k], last_.wheel_speed_radps[k], true,
                                   r.wheel_speed_valid[k]);
  }
  r.ground_speed_mps =
      apply(cfg.ground_speed, delayed(cfg.ground_speed).V, last_.ground_speed_mps, true, r.ground_speed_valid);
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    r.pressure_pa[k] =
        apply(cfg.pressure, delayed(cfg.pressure).P[k], last_.pressure_pa[k], false, r.pressure_valid[k]);
  }
  r.accel_mps2 = apply(cfg.accel, delayed(cfg.accel).ax, last_.accel_mps2, false, r.accel_valid);
  r.brake_demand_pa = state_.demand_pa;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double cmd = cmd_[k];
    const double x = state_.wheel[k].x;
    r.motor_limited[k] = std::fabs(cmd) > w_lim_[k] || (cmd > 0.0 && x >= p_.x_max) || (cmd < 0.0 && x <= 0.0);
  }
  last_ = r;
  return r;
}

}  // namespace abs_plant
