// [controller] numbers -> abs_bcu_params_t (hil/include/abs_hil/bcu_params.hpp).
#include "abs_hil/bcu_params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

namespace abs_hil {

namespace {

struct NumberKey {
  double lo, hi;
  std::function<void(abs_bcu_params_t&, double, bool qlf)> apply;
};

uint16_t periods_of(double seconds, double dt) {
  double n = std::round(seconds / dt);
  return static_cast<uint16_t>(std::min(std::max(n, 1.0), 65535.0));
}

// Every [controller] number the firmware takes, with its allowed range.
std::map<std::string, NumberKey> number_keys(double dt) {
  return {
      {"c1", {1e-6, 1e4, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.qlf.c1 : p.blf.c1) = float(v); }}},
      {"r1", {0, 1e7, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.qlf.r1 : p.blf.r1) = float(v); }}},
      {"d1_min", {-1e4, 0, [](abs_bcu_params_t& p, double v, bool) { p.blf.d1_min = p.qlf.d1_min = float(v); }}},
      {"d1_max", {0, 1e4, [](abs_bcu_params_t& p, double v, bool) { p.blf.d1_max = p.qlf.d1_max = float(v); }}},
      {"csmc_c", {0, 1e3, [](abs_bcu_params_t& p, double v, bool) { p.csmc.c = float(v); }}},
      {"eps1", {1e-3, 1e5, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.bs.c2 : p.csmc.eps1) = float(v); }}},
      {"eps2", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.csmc.eps2 = float(v); }}},
      {"phi", {1, 1e8, [](abs_bcu_params_t& p, double v, bool) { p.csmc.phi = float(v); }}},
      {"r2", {0, 1e6, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.bs.r2 : p.csmc.r2) = float(v); }}},
      {"d2_min", {-1e9, 0, [](abs_bcu_params_t& p, double v, bool) { p.csmc.d2_min = p.bs.d2_min = float(v); }}},
      {"d2_max", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.csmc.d2_max = p.bs.d2_max = float(v); }}},
      {"kp", {0, 1e10, [](abs_bcu_params_t& p, double v, bool) { p.pid.kp = float(v); }}},
      {"ki", {0, 1e12, [](abs_bcu_params_t& p, double v, bool) { p.pid.ki = float(v); }}},
      {"kd", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.pid.kd = float(v); }}},
      {"pi_kp", {1e-3, 1e5, [](abs_bcu_params_t& p, double v, bool) { p.pi.kp = float(v); }}},
      {"pi_ki", {0, 1e7, [](abs_bcu_params_t& p, double v, bool) { p.pi.ki = float(v); }}},
      {"smc_k", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.smc.k = float(v); }}},
      {"etm_zeta", {0, 2000, [](abs_bcu_params_t& p, double v, bool) { p.etm.zeta = float(v); }}},
      {"etm_theta", {0, 10, [](abs_bcu_params_t& p, double v, bool) { p.etm.theta = float(v); }}},
      {"etm_gamma", {0, 2000, [](abs_bcu_params_t& p, double v, bool) { p.etm.gamma = float(v); }}},
      {"heartbeat_s", {dt, 60, [dt](abs_bcu_params_t& p, double v, bool) { p.etm.heartbeat_periods = periods_of(v, dt); }}},
      {"min_interval_s", {dt, 1, [dt](abs_bcu_params_t& p, double v, bool) { p.etm.min_interval_periods = periods_of(v, dt); }}},
      {"onset_time_s", {0, 5, [](abs_bcu_params_t& p, double v, bool) { p.onset_time_s = float(v); }}},
      {"handover_speed_mps", {1, 30, [](abs_bcu_params_t& p, double v, bool) { p.handover_speed_mps = float(v); }}},
      {"escalate", {0, 1, [](abs_bcu_params_t& p, double v, bool) { p.escalate_reference = v >= 0.5; }}},
      {"escalate_d1_s", {1e-3, 10, [](abs_bcu_params_t& p, double v, bool) { p.escalate_d1_s = float(v); }}},
  };
}

abs_tyre_params_t nominal_tyre(const abs_plant::TyreModel& t) {
  abs_tyre_params_t p{};
  switch (t.kind) {
    case abs_plant::TyreKind::burckhardt:
      p.kind = ABS_TYRE_BURCKHARDT;
      p.c1 = float(t.c1); p.c2 = float(t.c2); p.c3 = float(t.c3);
      break;
    case abs_plant::TyreKind::pacejka:
      p.kind = ABS_TYRE_PACEJKA;
      p.B = float(t.B); p.C = float(t.C); p.D = float(t.D); p.E = float(t.E);
      break;
    case abs_plant::TyreKind::paper_literal:  // D sin(C atan(B lambda)) is Pacejka with E = 0
      p.kind = ABS_TYRE_PACEJKA;
      p.B = float(t.B); p.C = float(t.C); p.D = float(t.D); p.E = 0.0f;
      break;
  }
  return p;
}

}  // namespace

abs_bcu_params_t bcu_params_from_scenario(const Scenario& sc, const std::string& algorithm) {
  abs_algorithm_t alg;
  if (!abs_algorithm_from_name(algorithm.c_str(), &alg))
    throw ScenarioError(sc.source_path, "controller.algorithm",
                        "unknown algorithm '" + algorithm + "' (pid qlf blf bsmc nsmc nsmcf nsmcr)");
  abs_bcu_params_t p;
  abs_bcu_default_params(&p, alg);
  const auto& a = sc.aircraft;
  p.n_wheels = static_cast<uint16_t>(a.n_wheels);
  p.model.mass_kg = float(a.mass);
  p.model.g_mps2 = float(a.g);
  p.model.rho = float(a.rho);
  p.model.cy = float(a.cy);
  p.model.sy_m2 = float(a.sy);
  p.model.a_m = float(a.a);
  p.model.b_m = float(a.b);
  p.model.hc_m = float(a.hc);
  p.model.wheel_radius_m = float(a.wheel_radius);
  p.model.wheel_inertia = float(a.wheel_inertia);
  p.model.wheel_damping = float(a.wheel_damping);
  p.model.kb = float(a.kb);
  p.model.cb = float(a.cb);
  p.model.l0 = float(a.l0);
  // The runway the crew declares (Table 1 curves); by default the true first segment.
  const std::string& d = sc.controller.declared_runway;
  if (d == "dry") p.model.tyre = abs_tyre_dry_asphalt();
  else if (d == "wet") p.model.tyre = abs_tyre_wet_asphalt();
  else if (d == "icy") p.model.tyre = abs_tyre_ice();
  else p.model.tyre = nominal_tyre(sc.runway.front().tyre);
  p.p_max_pa = float(a.p_max);
  p.pid.out_max = float(a.p_max);
  p.u_max_radps = float(a.w_max);
  p.lambda_d = float(sc.controller.lambda_d);
  p.lambda_p = float(sc.controller.lambda_p);
  p.lambda_auto = sc.controller.lambda_auto;
  const bool qlf = alg == ABS_ALG_QLF;
  const auto keys = number_keys(sc.simulation.bcu_period_s);
  for (const auto& [k, v] : sc.controller.numbers) {
    auto it = keys.find(k);
    if (it == keys.end())
      throw ScenarioError(sc.source_path, "controller." + k, "not a firmware parameter");
    if (!(v >= it->second.lo && v <= it->second.hi)) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "must be in [%g, %g], got %g", it->second.lo, it->second.hi, v);
      throw ScenarioError(sc.source_path, "controller." + k, buf);
    }
    it->second.apply(p, v, qlf);
  }
  abs_bcu_t probe;
  if (!abs_bcu_init(&probe, &p))
    throw ScenarioError(sc.source_path, "controller",
                        "the firmware refused this parameter set (see docs/control-law.md for the valid ranges)");
  return p;
}

}  // namespace abs_hil
