// The plant's configuration: the reference configuration, the aircraft key
// table (ranges the scenario loader and the FMU accept), the pedal profile.
#include "abs_plant/plant_config.hpp"

#include <string>
#include <vector>

#ifndef ABS_PLANT_REFERENCE_AIRCRAFT
#define ABS_PLANT_REFERENCE_AIRCRAFT "plant_host/params/reference_aircraft.toml"
#endif

namespace abs_plant {

namespace {

// Every reference-aircraft symbol of SPEC section 2 (n_wheels is an integer and
// handled separately; x_max is derived from p_max / cb and cannot be set).
const std::vector<AircraftKeyInfo> kAircraftKeys = {
    // key, field, lo, hi, lo_open, hi_open, unit
    {"mass", &AircraftParams::mass, 100.0, 1.0e6, true, false, "kg"},
    {"g", &AircraftParams::g, 0.0, 30.0, true, false, "m/s^2"},
    {"rho", &AircraftParams::rho, 0.0, 2.0, false, false, "kg/m^3"},
    {"cy", &AircraftParams::cy, 0.0, 5.0, false, false, "-"},
    {"sy", &AircraftParams::sy, 0.0, 2000.0, false, false, "m^2"},
    {"cx", &AircraftParams::cx, 0.0, 5.0, false, false, "-"},
    {"sx", &AircraftParams::sx, 0.0, 2000.0, false, false, "m^2"},
    {"ti", &AircraftParams::ti, -1.0e6, 1.0e6, false, false, "N"},
    {"kt", &AircraftParams::kt, -1.0e5, 1.0e5, false, false, "N s/m"},
    {"mu_r", &AircraftParams::mu_r, 0.0, 0.5, false, false, "-"},
    {"a", &AircraftParams::a, 0.0, 100.0, true, false, "m"},
    {"b", &AircraftParams::b, 0.0, 100.0, true, false, "m"},
    {"hc", &AircraftParams::hc, 0.0, 20.0, false, false, "m"},
    {"ht", &AircraftParams::ht, -20.0, 20.0, false, false, "m"},
    {"wheel_radius", &AircraftParams::wheel_radius, 0.05, 3.0, true, false, "m"},
    {"wheel_inertia", &AircraftParams::wheel_inertia, 0.01, 1000.0, true, false, "kg m^2"},
    {"wheel_damping", &AircraftParams::wheel_damping, 0.0, 1000.0, false, false, "N m s"},
    {"kb", &AircraftParams::kb, 0.0, 1.0, true, false, "N m/Pa"},
    {"cb", &AircraftParams::cb, 0.0, 1.0e13, true, false, "Pa/m"},
    {"l0", &AircraftParams::l0, 0.0, 0.1, true, false, "m/rev"},
    {"w_max", &AircraftParams::w_max, 0.0, 1.0e5, true, false, "rad/s"},
    {"p_max", &AircraftParams::p_max, 0.0, 1.0e9, true, false, "Pa"},
    {"tau_m", &AircraftParams::tau_m, 0.0, 1.0, true, false, "s"},
    {"stop_speed", &AircraftParams::stop_speed, 0.0, 10.0, true, false, "m/s"},
};

}  // namespace

double pilot_demand(const PilotConfig& pilot, double t_s) {
  const std::vector<PilotPoint>& p = pilot.profile;
  if (p.empty()) return t_s >= pilot.apply_time_s ? pilot.demand_pa : 0.0;
  if (t_s < p.front().t_s) return 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (t_s < p[i].t_s) {
      const double f = (t_s - p[i - 1].t_s) / (p[i].t_s - p[i - 1].t_s);
      return p[i - 1].demand_pa + f * (p[i].demand_pa - p[i - 1].demand_pa);
    }
  }
  return p.back().demand_pa;
}

const std::vector<AircraftKeyInfo>& aircraft_keys() { return kAircraftKeys; }

std::string reference_aircraft_path() { return ABS_PLANT_REFERENCE_AIRCRAFT; }

PlantConfig reference_plant_config() {
  PlantConfig c;
  c.aircraft.x_max = c.aircraft.p_max / c.aircraft.cb;
  c.pilot.demand_pa = c.aircraft.p_max;
  return c;
}

const RunwaySegment& segment_at(const PlantConfig& config, double s_m) {
  std::size_t i = 0;
  while (i + 1 < config.runway.size() && s_m >= config.runway[i + 1].from_m) ++i;
  return config.runway[i];
}

}  // namespace abs_plant
