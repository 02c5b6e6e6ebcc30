// [controller] numbers -> abs_bcu_params_t (hil/include/abs_hil/bcu_params.hpp).
#include "abs_hil/bcu_params.hpp"

#include "abs_hil/controller_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace abs_hil {

namespace {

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
  {
    std::string names;
    for (const std::string& a : controller_algorithms()) names += (names.empty() ? "" : " ") + a;
    throw ScenarioError(sc.source_path, "controller.algorithm", "unknown algorithm '" + algorithm + "' (" + names + ")");
  }
  abs_bcu_params_t p;
  abs_bcu_default_params(&p, alg);
  const auto& a = sc.aircraft;
  p.n_wheels = static_cast<uint16_t>(a.n_wheels);
  // a parameter mismatch ([controller] *_error) is what the BCU is told
  const ControllerConfig& cc = sc.controller;
  p.model.mass_kg = float(a.mass * (1.0 + cc.mass_error));
  p.model.g_mps2 = float(a.g);
  p.model.rho = float(a.rho);
  p.model.cy = float(a.cy);
  p.model.sy_m2 = float(a.sy);
  p.model.cx = float(a.cx);
  p.model.sx_m2 = float(a.sx);
  p.model.a_m = float(a.a);
  p.model.b_m = float(a.b);
  p.model.hc_m = float(a.hc);
  p.model.wheel_radius_m = float(a.wheel_radius * (1.0 + cc.wheel_radius_error));
  p.model.wheel_inertia = float(a.wheel_inertia);
  p.model.wheel_damping = float(a.wheel_damping);
  p.model.kb = float(a.kb * (1.0 + cc.brake_gain_error));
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
  const double dt = sc.simulation.bcu_period_s;
  for (const auto& [k, v] : sc.controller.numbers) {
    const ControllerKey* key = find_controller_key(k);
    if (!key) throw ScenarioError(sc.source_path, "controller." + k, "not a firmware parameter");
    const double lo = key->lo_for(dt);
    if (!(v >= lo && v <= key->hi)) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "must be in [%g, %g], got %g", lo, key->hi, v);
      throw ScenarioError(sc.source_path, "controller." + k, buf);
    }
    apply_controller_key(*key, p, v, qlf, dt);
  }
  abs_bcu_t probe;
  if (!abs_bcu_init(&probe, &p))
    throw ScenarioError(sc.source_path, "controller",
                        "the firmware refused this parameter set (see docs/control-law.md for the valid ranges)");
  return p;
}

}  // namespace abs_hil
