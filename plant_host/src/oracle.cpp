#include "abs_plant/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "abs_plant/plant.hpp"

namespace abs_plant {

namespace {

// The peak of each runway segment, by distance from brake application.
struct Peaks {
  std::vector<double> from, mu_peak, lambda_peak;
  explicit Peaks(const PlantConfig& sc) {
    for (const auto& seg : sc.runway) {
      const TyrePeak pk = seg.tyre.peak();
      from.push_back(seg.from_m);
      mu_peak.push_back(pk.mu_peak);
      lambda_peak.push_back(pk.lambda_peak);
    }
  }
  std::size_t segment(double s) const {
    std::size_t i = 0;
    while (i + 1 < from.size() && s >= from[i + 1]) ++i;
    return i;
  }
};

// The aircraft's dV/dt (eq. 1) with its main wheels' friction coefficients
// summing to mu_sum, and the loads it solved (L); it does not roll backwards.
double aircraft_dv(const AircraftParams& p, double V, double mu_sum, LoadSolution& L) {
  L = solve_loads(p, V, mu_sum);
  const double dV = -(L.drag + mu_sum * L.N_m + p.mu_r * L.N_n - L.thrust) / p.mass;
  return (V <= 0.0 && dV < 0.0) ? 0.0 : dV;
}

// Runs period by period from V = v0, s = 0 until V falls below the stop speed
// (the crossing interpolated inside the last period) or t_max: step(t)
// advances the run by one period from t and gives its [V, s].
template <class Step>
OracleResult run_to_stop(const PlantConfig& sc, Step step) {
  const AircraftParams& p = sc.aircraft;
  const double dt = sc.simulation.bcu_period_s;
  OracleResult r;
  Eigen::Vector2d y(sc.v0, 0.0);
  double t = 0.0;
  if (y[0] <= p.stop_speed) {
    r.stopped = true;
    return r;
  }
  while (t < sc.t_max) {
    const Eigen::Vector2d y0 = y;
    y = step(t);
    if (y[0] <= p.stop_speed) {
      const double f = (y0[0] - p.stop_speed) / (y0[0] - y[0]);
      r.stopped = true;
      r.time_s = t + f * dt;
      r.distance_m = y0[1] + f * (y[1] - y0[1]);
      r.mean_decel_mps2 = (sc.v0 - p.stop_speed) / r.time_s;
      return r;
    }
    t += dt;
  }
  r.time_s = t;
  r.distance_m = y[1];
  r.mean_decel_mps2 = (sc.v0 - y[0]) / t;
  return r;
}

}  // namespace

OracleResult oracle_run(const PlantConfig& sc) {
  const AircraftParams& p = sc.aircraft;
  const Peaks peaks(sc);
  // y = [V, s]; every main wheel at the peak of the segment under the aircraft.
  auto deriv = [&](const Eigen::Vector2d& y) {
    const double V = y[0];
    LoadSolution L;
    return Eigen::Vector2d(aircraft_dv(p, V, p.n_wheels * peaks.mu_peak[peaks.segment(y[1])], L), V);
  };

  const int n = std::max(1, sc.simulation.substeps);
  const double h = sc.simulation.bcu_period_s / n;
  Eigen::Vector2d y(sc.v0, 0.0);
  return run_to_stop(sc, [&](double) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d k1 = deriv(y);
      const Eigen::Vector2d k2 = deriv(y + 0.5 * h * k1);
      const Eigen::Vector2d k3 = deriv(y + 0.5 * h * k2);
      const Eigen::Vector2d k4 = deriv(y + h * k3);
      y += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      y[0] = std::max(y[0], 0.0);
    }
    return y;
  });
}

double oracle_distance(const PlantConfig& config) { return oracle_run(config).distance_m; }

double reachable_pressure(const AircraftParams& p, double t_s, double demand_start_s, double max_demand_pa) {
  if (demand_start_s < 0.0 || t_s <= demand_start_s) return 0.0;
  const double u = t_s - demand_start_s;
  const double travel_per_rad = p.l0 / (2.0 * M_PI);
  // rad turned from rest (past 40 tau_m the lag's transient is below 1e-17 of it)
  const double lag = u > 40.0 * p.tau_m ? p.tau_m : p.tau_m * (1.0 - std::exp(-u / p.tau_m));
  const double turned = p.w_max * (u - lag);
  return std::min({p.cb * travel_per_rad * turned, p.p_max, max_demand_pa});
}

namespace {

// One wheel of the bound (all main wheels alike: the same pressure bound, load
// and runway). y = [V, s, w].
struct BoundWheel {
  const PlantConfig& sc;
  const AircraftParams& p;
  const Peaks peaks;
  bool holding = false;  // at the segment's peak slip

  explicit BoundWheel(const PlantConfig& config) : sc(config), p(config.aircraft), peaks(config) {}
  double slip(const Eigen::Vector3d& y) const {
    return y[0] > 0.0 ? std::clamp(1.0 - y[2] * p.wheel_radius / y[0], 0.0, 1.0) : 0.0;
  }
  // d/dt of y under brake torque kb P (apply) or at the peak (holding)
  Eigen::Vector3d deriv(const Eigen::Vector3d& y, double pressure) const {
    const std::size_t i = peaks.segment(y[1]);
    const double V = y[0];
    const double mu = holding ? peaks.mu_peak[i] : sc.runway[i].tyre.mu(slip(y));
    LoadSolution L;
    const double dV = aircraft_dv(p, V, p.n_wheels * mu, L);
    double dw;
    if (holding) {
      dw = (1.0 - peaks.lambda_peak[i]) * dV / p.wheel_radius;
    } else {
      const double torque = mu * L.N_m * p.wheel_radius - p.wheel_damping * y[2] - p.kb * pressure;
      dw = (y[2] <= 0.0 && torque < 0.0) ? 0.0 : torque / p.wheel_inertia;
    }
    return Eigen::Vector3d(dV, V, dw);
  }
  // the brake torque that holds the wheel at the peak slip in state y
  double hold_torque(const Eigen::Vector3d& y) const {
    const std::size_t i = peaks.segment(y[1]);
    LoadSolution L;
    const double dV = aircraft_dv(p, y[0], p.n_wheels * peaks.mu_peak[i], L);
    const double dw = (1.0 - peaks.lambda_peak[i]) * dV / p.wheel_radius;
    return peaks.mu_peak[i] * L.N_m * p.wheel_radius - p.wheel_damping * y[2] - p.wheel_inertia * dw;
  }
  // after a sub-step: take up the hold where the slip reached the peak, leave
  // it where the segment's peak slip is higher or (judge_torque: once a period)
  // where the torque no longer holds the wheel there. Holding up to a period
  // too long only lowers the bound.
  void settle(Eigen::Vector3d& y, double pressure, bool judge_torque) {
    const std::size_t i = peaks.segment(y[1]);
    const double lam = slip(y);
    if (!holding && lam >= peaks.lambda_peak[i]) holding = true;
    if (holding && (lam < peaks.lambda_peak[i] - 1e-9 || (judge_torque && p.kb * pressure < hold_torque(y)))) {
      holding = lam > peaks.lambda_peak[i];
    }
    if (holding) y[2] = (1.0 - peaks.lambda_peak[i]) * y[0] / p.wheel_radius;
  }
};

}  // namespace

OracleResult actuator_bound_run(const PlantConfig& sc) {
  const AircraftParams& p = sc.aircraft;
  BoundWheel wheel(sc);
  const double dt = sc.simulation.bcu_period_s;
  double slope = 0.0;
  for (const auto& seg : sc.runway) slope = std::max(slope, seg.tyre.max_slope());
  Eigen::Vector3d y(sc.v0, 0.0, sc.v0 / p.wheel_radius);
  double demand_start = -1.0, max_demand = 0.0;
  auto pressure_at = [&](double tt) {
    const double d = pilot_demand(sc.pilot, tt);
    if (d > 0.0 && demand_start < 0.0) demand_start = tt;
    max_demand = std::max(max_demand, d);
    return reachable_pressure(p, tt, demand_start, max_demand);
  };
  return run_to_stop(sc, [&](double t) {
    // sub-steps under the wheel's stiffness R^2 N mu' / (J V), as the plant's
    // rule, while the wheel is integrated; at the peak the run is the oracle's
    // smooth point mass (time constants of seconds): one RK4 step a period,
    // which gives the bound of four to the record's ten digits (dry, wet, icy
    // and three switching runways, measured 2026-12-25), but in a period that
    // crosses into another runway segment
    const double N = p.mass * p.g / p.n_wheels;
    const double stiff = p.wheel_radius * p.wheel_radius * N * slope / (p.wheel_inertia * std::max(y[0], 0.5));
    const int least = std::max(1, sc.simulation.substeps);
    const bool crossing = wheel.peaks.segment(y[1]) != wheel.peaks.segment(y[1] + y[0] * dt);  // friction steps there
    const int n = (wheel.holding && !crossing) ? 1 : std::clamp(static_cast<int>(std::ceil(dt * stiff)), least, 2000);
    const double h = dt / n;
    double p0 = pressure_at(t);
    for (int j = 0; j < n; ++j) {
      const double tj = t + j * h;
      const double pm = pressure_at(tj + 0.5 * h), p1 = pressure_at(tj + h);
      const Eigen::Vector3d k1 = wheel.deriv(y, p0);
      const Eigen::Vector3d k2 = wheel.deriv(y + 0.5 * h * k1, pm);
      const Eigen::Vector3d k3 = wheel.deriv(y + 0.5 * h * k2, pm);
      const Eigen::Vector3d k4 = wheel.deriv(y + h * k3, p1);
      y += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      y[0] = std::max(y[0], 0.0);
      y[2] = std::max(y[2], 0.0);
      wheel.settle(y, p1, j + 1 == n);
      p0 = p1;
    }
    return Eigen::Vector2d(y[0], y[1]);
  });
}

double actuator_bound_distance(const PlantConfig& config) { return actuator_bound_run(config).distance_m; }

}  // namespace abs_plant
