// A scenario's BCU parameter set (hil/include/abs_hil/bcu_params.hpp).
#include "abs_hil/bcu_params.hpp"

namespace abs_hil {

BcuConfig bcu_config_from_scenario(const Scenario& sc, const std::string& algorithm) {
  const ControllerConfig& cc = sc.controller;
  const std::string& file = sc.source_path;
  BcuConfig c = cc.file;
  bcu_algorithm(algorithm, file, "controller.algorithm");
  c.source = file;
  c.algorithm = algorithm;
  if (cc.n_wheels > 0) c.n_wheels = cc.n_wheels;
  if (c.n_wheels != sc.aircraft.n_wheels)
    throw ScenarioError(file, cc.n_wheels > 0 ? "controller.n_wheels" : "controller.parameters",
                        "the BCU is configured for " + std::to_string(c.n_wheels) + " wheels, the aircraft has " +
                            std::to_string(sc.aircraft.n_wheels) + " (aircraft.n_wheels): give a parameter file "
                            "for them or set controller.n_wheels");
  c.period_s = sc.simulation.bcu_period_s;
  c.lambda_auto = cc.lambda_auto;
  c.lambda_d = cc.lambda_d;
  c.lambda_p = cc.lambda_p;
  if (!cc.declared_runway.empty()) c.declared_runway = cc.declared_runway;
  for (const auto& [k, v] : cc.numbers) {
    check_bcu_gain(k, v, c.period_s, file, "controller." + k);
    c.gains[k] = v;
  }
  // what the aircraft tells its BCU at the stop: the weight and balance
  const auto& a = sc.aircraft;
  c.model["mass_kg"] = a.mass * (1.0 + cc.mass_error);
  c.model["a_m"] = a.a;
  c.model["b_m"] = a.b;
  c.model["hc_m"] = a.hc;
  // ... and a mismatch the scenario states against the aircraft
  if (cc.wheel_radius_error) c.model["wheel_radius_m"] = a.wheel_radius * (1.0 + *cc.wheel_radius_error);
  if (cc.brake_gain_error) c.model["kb"] = a.kb * (1.0 + *cc.brake_gain_error);
  c.restart_at_s.clear();
  for (const FaultConfig& f : sc.faults)
    if (f.kind == "bcu_restart") c.restart_at_s.push_back(f.start_s);
  return c;
}

abs_bcu_params_t bcu_params_from_scenario(const Scenario& sc, const std::string& algorithm) {
  return bcu_firmware_params(bcu_config_from_scenario(sc, algorithm), "controller");
}

}  // namespace abs_hil
