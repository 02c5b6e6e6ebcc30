#include "abs_plant/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "abs_plant/plant.hpp"

namespace abs_plant {

OracleResult oracle_run(const PlantConfig& sc) {
  const AircraftParams& p = sc.aircraft;
  std::vector<double> from, mu_peak;
  for (const auto& seg : sc.runway) {
    from.push_back(seg.from_m);
    mu_peak.push_back(seg.tyre.peak().mu_peak);
  }
  auto peak_at = [&](double s) {
    std::size_t i = 0;
    while (i + 1 < from.size() && s >= from[i + 1]) ++i;
    return mu_peak[i];
  };
  // y = [V, s]; every main wheel at the peak of the segment under the aircraft.
  auto deriv = [&](const Eigen::Vector2d& y) {
    const double V = y[0];
    const double mu_sum = p.n_wheels * peak_at(y[1]);
    const LoadSolution L = solve_loads(p, V, mu_sum);
    double dV = -(L.drag + mu_sum * L.N_m + p.mu_r * L.N_n - L.thrust) / p.mass;
    if (V <= 0.0 && dV < 0.0) dV = 0.0;
    return Eigen::Vector2d(dV, V);
  };

  OracleResult r;
  const double dt = sc.simulation.bcu_period_s;
  const int n = std::max(1, sc.simulation.substeps);
  const double h = dt / n;
  Eigen::Vector2d y(sc.v0, 0.0);
  double t = 0.0;
  if (y[0] <= p.stop_speed) {
    r.stopped = true;
    return r;
  }
  while (t < sc.t_max) {
    const Eigen::Vector2d y0 = y;
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d k1 = deriv(y);
      const Eigen::Vector2d k2 = deriv(y + 0.5 * h * k1);
      const Eigen::Vector2d k3 = deriv(y + 0.5 * h * k2);
      const Eigen::Vector2d k4 = deriv(y + h * k3);
      y += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      y[0] = std::max(y[0], 0.0);
    }
    if (y[0] <= p.stop_speed) {  // interpolate the crossing inside the last period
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

double oracle_distance(const PlantConfig& config) { return oracle_run(config).distance_m; }

}  // namespace abs_plant
