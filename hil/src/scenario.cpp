// Scenario loader (SPEC section 8). Every refusal is one line naming the file,
// the dotted key and what is allowed. The plant's tables fill the
// abs_plant::PlantConfig base (ranges of [aircraft] from abs_plant::aircraft_keys),
// [controller] and [[fault]] the harness's own fields.
#include "abs_hil/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "abs_hil/controller_keys.hpp"
#include "toml_reader.hpp"

namespace abs_hil {

namespace {

using abs_plant::AircraftParams;
using abs_plant::kMaxSensorDelay;
using abs_plant::kMaxWheels;
using abs_plant::PilotPoint;
using abs_plant::RunwaySegment;
using abs_plant::SensorChannelConfig;
using abs_plant::TyreModel;



// ---- the key tables (extend here) -------------------------------------------

// Optional numeric controller keys (stored in ControllerConfig::numbers) come
// from the one table, abs_hil::controller_keys(); any finite value is accepted
// here, bcu_params_from_scenario checks the range. The algorithm names are the
// firmware's (abs_algorithm_name).
std::vector<std::string> controller_key_names() {
  std::vector<std::string> v;
  for (const ControllerKey& k : controller_keys()) v.emplace_back(k.key);
  return v;
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> v;
  for (int k = 0; k < static_cast<int>(ABS_ALG_COUNT); ++k) v.emplace_back(abs_algorithm_name(static_cast<abs_algorithm_t>(k)));
  return v;
}


const std::vector<std::string> kTopLevel = {"scenario", "aircraft", "runway", "controller",
                                            "sensors",  "simulation", "pilot", "fault"};

// [[fault]] kinds and the keys each takes besides kind, start and duration.
struct FaultKindKeys {
  const char* kind;
  std::vector<std::string> keys;
};
const std::vector<FaultKindKeys> kFaultKinds = {
    {"sensor_dropout", {"signal", "wheel", "probability"}},
    {"sensor_stuck", {"signal", "wheel", "value", "noise_std"}},
    {"sensor_noise", {"signal", "wheel", "noise_std"}},
    {"sensor_bitflip", {"signal", "wheel", "bit"}},
    {"sensor_stuck_bit", {"signal", "wheel", "bit", "level"}},
    {"sensor_bias", {"signal", "wheel", "bias"}},
    {"sensor_gain", {"signal", "wheel", "gain"}},
    {"sensor_drift", {"signal", "wheel", "rate"}},
    {"frame_loss", {"frame", "probability", "wheel", "burst_enter", "burst_leave"}},
    {"frame_delay", {"frame", "delay_periods", "wheel"}},
    {"frame_duplicate", {"frame", "probability", "wheel"}},
    {"frame_reorder", {"frame", "probability", "wheel"}},
    {"frame_corrupt", {"frame", "probability", "bit", "wheel"}},
    {"emac_saturation", {"wheel", "fraction"}},
    {"actuator_stuck", {"wheel"}},
    {"bcu_restart", {}},
    {"bcu_hang", {}},
    {"runway_patch", {"patch_from", "patch_to", "c1", "c2", "c3"}},
};
const std::vector<std::string> kFaultSignals = {"wheel_speed", "ground_speed", "pressure", "weight_on_wheels",
                                                "emac_saturated", "emac_fault"};
const std::vector<std::string> kFaultFrames = {"rdu", "emac_fb", "demand", "cmd", "status", "all"};

// ---- reading helpers ----------------------------------------------------------

std::vector<std::string> aircraft_key_names() {
  std::vector<std::string> keys;
  for (const auto& k : abs_plant::aircraft_keys()) keys.emplace_back(k.key);
  keys.emplace_back("n_wheels");
  return keys;
}

void read_aircraft(const Reader& r, const toml::table& t, AircraftParams& p) {
  r.check_keys(t, "aircraft", aircraft_key_names(), "aircraft key");
  for (const auto& k : abs_plant::aircraft_keys())
    p.*(k.field) = r.number(t, k.key, "aircraft", Range{k.lo, k.hi, k.lo_open, k.hi_open}, p.*(k.field));
  p.n_wheels = static_cast<int>(r.integer(t, "n_wheels", "aircraft", 1, kMaxWheels, p.n_wheels));
  p.x_max = p.p_max / p.cb;
}

void read_reference_aircraft(const std::string& path, AircraftParams& p) {
  const toml::table root = parse_toml_file(path);
  Reader r{path};
  r.check_keys(root, "", {"aircraft"}, "table");
  const toml::table* t = r.table(root, "aircraft", "");
  if (!t) r.fail("aircraft", "missing [aircraft] table in the aircraft parameter file");
  read_aircraft(r, *t, p);
}

RunwaySegment read_segment(const Reader& r, const toml::table& t, std::size_t index) {
  const std::string prefix = "runway[" + std::to_string(index) + "]";
  RunwaySegment seg;
  const std::string model =
      r.choice(t, "model", prefix, {"burckhardt", "pacejka", "paper_literal"}, "burckhardt");
  std::vector<std::string> allowed = {"from", "model", "name"};
  if (model == "burckhardt") allowed.insert(allowed.end(), {"c1", "c2", "c3"});
  else if (model == "pacejka") allowed.insert(allowed.end(), {"B", "C", "D", "E"});
  else allowed.insert(allowed.end(), {"D", "B", "C"});
  r.check_keys(t, prefix, allowed, std::string("key for model " + model).c_str());

  if (index > 0 && !t.get("from")) r.fail(prefix + ".from", "missing; required for every segment after the first");
  seg.from_m = r.number(t, "from", prefix, closed(0.0, 1.0e6), 0.0);
  seg.name = r.string(t, "name", prefix, "");
  try {
    if (model == "burckhardt") {
      seg.tyre = TyreModel::make_burckhardt(r.number(t, "c1", prefix, open_closed(0.0, 5.0), 1.2801),
                                            r.number(t, "c2", prefix, open_closed(0.0, 1000.0), 23.99),
                                            r.number(t, "c3", prefix, closed(0.0, 5.0), 0.52));
    } else if (model == "pacejka") {
      seg.tyre = TyreModel::make_pacejka(r.number(t, "B", prefix, open_closed(0.0, 1000.0), 10.0),
                                         r.number(t, "C", prefix, open_closed(0.0, 5.0), 1.9),
                                         r.number(t, "D", prefix, open_closed(0.0, 5.0), 1.0),
                                         r.number(t, "E", prefix, closed(-10.0, 1.0), 0.97));
    } else {
      const double D = r.number(t, "D", prefix, open_closed(0.0, 5.0), 1.2801);
      const double B = r.number(t, "B", prefix, open_closed(0.0, 1000.0), 23.99);
      const double C = r.number(t, "C", prefix, closed(0.0, 5.0), 0.52);
      if (C == 0.0)
        r.fail(prefix + ".C",
               "paper_literal with C = 0 gives zero friction at every slip; allowed (0, 5] "
               "(Table 1 is Burckhardt: use model = \"burckhardt\")");
      seg.tyre = TyreModel::make_paper_literal(D, B, C);
    }
  } catch (const std::invalid_argument& e) {
    r.fail(prefix + ".model", e.what());
  }
  return seg;
}

void read_channel(const Reader& r, const toml::table& sensors, const std::string& name, SensorChannelConfig& c) {
  const toml::table* t = r.table(sensors, name, "sensors");
  if (!t) return;
  const std::string prefix = "sensors." + name;
  r.check_keys(*t, prefix, {"noise_std", "quant_step", "delay_periods", "dropout"}, "sensor key");
  c.noise_std = r.number(*t, "noise_std", prefix, closed(0.0, 1.0e12), c.noise_std);
  c.quant_step = r.number(*t, "quant_step", prefix, closed(0.0, 1.0e12), c.quant_step);
  c.delay_periods = static_cast<int>(r.integer(*t, "delay_periods", prefix, 0, kMaxSensorDelay, c.delay_periods));
  c.dropout = r.number(*t, "dropout", prefix, Range{0.0, 1.0, false, true}, c.dropout);
}

FaultConfig read_fault(const Reader& r, const toml::table& t, std::size_t index, const Scenario& sc) {
  const std::string prefix = "fault[" + std::to_string(index) + "]";
  std::vector<std::string> names;
  for (const auto& k : kFaultKinds) names.emplace_back(k.kind);
  if (!t.get("kind")) r.fail(prefix + ".kind", "missing; one of: " + join(names));
  FaultConfig f;
  f.kind = r.choice(t, "kind", prefix, names, "");
  std::vector<std::string> allowed = {"kind", "start", "duration"};
  for (const auto& k : kFaultKinds)
    if (f.kind == k.kind) allowed.insert(allowed.end(), k.keys.begin(), k.keys.end());
  r.check_keys(t, prefix, allowed, std::string("key for fault kind " + f.kind).c_str());
  f.start_s = r.number(t, "start", prefix, closed(0.0, sc.t_max), 0.0);
  f.duration_s = r.number(t, "duration", prefix, closed(0.0, 86400.0), 0.0);
  f.signal = r.choice(t, "signal", prefix, kFaultSignals, f.signal);
  f.wheel = static_cast<int>(r.integer(t, "wheel", prefix, -1, sc.aircraft.n_wheels - 1, -1));
  if (f.signal == "ground_speed" && t.get("wheel"))
    r.fail(prefix + ".wheel", "not used with signal = \"ground_speed\" (one ground speed)");
  if (f.signal == "weight_on_wheels" && t.get("wheel"))
    r.fail(prefix + ".wheel", "not used with signal = \"weight_on_wheels\" (one switch)");
  if (f.signal == "weight_on_wheels" && f.kind != "sensor_stuck" && f.kind != "sensor_dropout")
    r.fail(prefix + ".signal", "weight_on_wheels is a switch: only sensor_stuck (value 0 or 1) and sensor_dropout");
  if (f.signal == "weight_on_wheels" && t.get("noise_std"))
    r.fail(prefix + ".noise_std", "not used with signal = \"weight_on_wheels\" (a switch has no noise)");
  const bool status = f.signal == "emac_saturated" || f.signal == "emac_fault";
  if (status && f.kind != "sensor_stuck")
    r.fail(prefix + ".signal", f.signal + " is an EMAC_FB status bit: only sensor_stuck (value 0 or 1)");
  if (status && !t.get("value"))
    r.fail(prefix + ".value", "required with signal = \"" + f.signal + "\": 0 (the bit held clear) or 1 (held set)");
  if (status && t.get("noise_std"))
    r.fail(prefix + ".noise_std", "not used with signal = \"" + f.signal + "\" (a status bit has no noise)");
  f.has_value = t.get("value") != nullptr;
  f.value = r.number(t, "value", prefix, closed(0.0, 1.0e9), 0.0);
  if (status && f.value != 0.0 && f.value != 1.0) r.fail(prefix + ".value", "a status bit is 0 or 1");
  f.noise_std = r.number(t, "noise_std", prefix, closed(0.0, 1.0e9), 0.0);
  f.bit = static_cast<int>(r.integer(t, "bit", prefix, 0, 63, 0));
  if ((f.kind == "sensor_bitflip" || f.kind == "sensor_stuck_bit") && f.bit > 15)
    r.fail(prefix + ".bit", "a raw signal has 16 bits: allowed [0, 15]");
  f.level = static_cast<int>(r.integer(t, "level", prefix, 0, 1, 0));
  f.bias = r.number(t, "bias", prefix, closed(-1.0e9, 1.0e9), 0.0);
  f.gain = r.number(t, "gain", prefix, closed(0.0, 10.0), 1.0);
  f.rate = r.number(t, "rate", prefix, closed(-1.0e9, 1.0e9), 0.0);
  f.probability = r.number(t, "probability", prefix, closed(0.0, 1.0), 1.0);
  if ((t.get("burst_enter") != nullptr) != (t.get("burst_leave") != nullptr))
    r.fail(prefix + (t.get("burst_enter") ? ".burst_leave" : ".burst_enter"),
           "burst_enter and burst_leave go together (a Gilbert-Elliott channel)");
  f.burst_enter = r.number(t, "burst_enter", prefix, Range{0.0, 1.0, true, false}, 0.0);
  f.burst_leave = r.number(t, "burst_leave", prefix, Range{0.0, 1.0, true, false}, 0.0);
  f.frame = r.choice(t, "frame", prefix, kFaultFrames, "all");
  if (f.kind.rfind("frame_", 0) == 0 && t.get("wheel") &&
      (f.frame == "demand" || f.frame == "status" || f.frame == "all"))
    r.fail(prefix + ".wheel", "only with frame = \"emac_fb\" (that EMAC's feedback), \"cmd\" or \"rdu\" (the bank of that wheel)");
  f.delay_periods = static_cast<int>(r.integer(t, "delay_periods", prefix, 1, 1000, 1));
  f.fraction = r.number(t, "fraction", prefix, closed(0.0, 1.0), 0.1);
  if (f.kind == "runway_patch") {
    if (!t.get("patch_from") || !t.get("patch_to"))
      r.fail(prefix + ".patch_from", "runway_patch needs patch_from and patch_to (m)");
    f.patch_from_m = r.number(t, "patch_from", prefix, closed(0.0, 1.0e6), 0.0);
    f.patch_to_m = r.number(t, "patch_to", prefix, closed(0.0, 1.0e6), 0.0);
    if (!(f.patch_to_m > f.patch_from_m))
      r.fail(prefix + ".patch_to", "must be greater than patch_from (" + num(f.patch_from_m) + ")");
    try {
      f.tyre = TyreModel::make_burckhardt(r.number(t, "c1", prefix, open_closed(0.0, 5.0), 0.05),
                                          r.number(t, "c2", prefix, open_closed(0.0, 1000.0), 306.39),
                                          r.number(t, "c3", prefix, closed(0.0, 5.0), 0.0));
    } catch (const std::invalid_argument& e) {
      r.fail(prefix + ".c1", e.what());
    }
  }
  return f;
}

// [pilot] profile = [[t_s, demand_pa], ...]: at least one point, times in
// [0, 86400] s strictly increasing, demands in [0, p_max].
std::vector<PilotPoint> read_profile(const Reader& r, const toml::node& n, double p_max) {
  const std::string key = "pilot.profile";
  const toml::array* arr = n.as_array();
  if (!arr) r.fail(key, std::string("expected an array of [t_s, demand_pa] points, got ") + type_name(n.type()));
  if (arr->empty()) r.fail(key, "needs at least one [t_s, demand_pa] point");
  const Range time_range = closed(0.0, 86400.0);
  const Range demand_range = closed(0.0, p_max);
  std::vector<PilotPoint> points;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string pkey = key + "[" + std::to_string(i) + "]";
    const toml::array* pt = (*arr)[i].as_array();
    if (!pt || pt->size() != 2)
      r.fail(pkey, std::string("expected a point [t_s, demand_pa] of two numbers, got ") +
                       (pt ? "an array of " + std::to_string(pt->size()) : std::string(type_name((*arr)[i].type()))));
    double v[2];
    for (std::size_t j = 0; j < 2; ++j) {
      const toml::node& e = (*pt)[j];
      if (auto iv = e.as_integer()) v[j] = static_cast<double>(iv->get());
      else if (auto fv = e.as_floating_point()) v[j] = fv->get();
      else r.fail(pkey, std::string(j == 0 ? "t_s" : "demand_pa") + ": expected a number, got " + type_name(e.type()));
    }
    if (!std::isfinite(v[0]) || !time_range.contains(v[0]))
      r.fail(pkey, "t_s " + num(v[0]) + " s out of range, allowed " + time_range.str());
    if (!std::isfinite(v[1]) || !demand_range.contains(v[1]))
      r.fail(pkey, "demand_pa " + num(v[1]) + " Pa out of range, allowed " + demand_range.str() + " (aircraft.p_max)");
    if (!points.empty() && !(v[0] > points.back().t_s))
      r.fail(pkey, "times must strictly increase: t_s " + num(v[0]) + " s is not greater than " +
                       num(points.back().t_s) + " s");
    points.push_back(PilotPoint{v[0], v[1]});
  }
  return points;
}

}  // namespace

const std::vector<std::string>& fault_kinds() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& k : kFaultKinds) v.emplace_back(k.kind);
    return v;
  }();
  return names;
}

const std::vector<std::string>& controller_number_keys() {
  static const std::vector<std::string> names = controller_key_names();
  return names;
}

const std::vector<std::string>& controller_algorithms() {
  static const std::vector<std::string> names = algorithm_names();
  return names;
}

bool fault_active(const FaultConfig& f, double t_s, double dt_s) {
  return fault_window_active(f.start_s, f.duration_s, t_s, dt_s);
}

std::vector<BcuTaskFault> bcu_task_faults(const std::vector<FaultConfig>& faults) {
  std::vector<BcuTaskFault> v;
  for (const FaultConfig& f : faults)
    if (f.kind == "bcu_restart" || f.kind == "bcu_hang") v.push_back({f.kind == "bcu_hang", f.start_s, f.duration_s});
  return v;
}

Scenario reference_scenario() {
  Scenario s;
  static_cast<abs_plant::PlantConfig&>(s) = abs_plant::reference_plant_config();
  return s;
}

namespace {

// [scenario], then the reference aircraft file and the scenario's [aircraft] overrides
void read_scenario_and_aircraft(const Reader& r, const toml::table& root, const std::string& path, Scenario& sc) {
  static const toml::table kEmpty;
  const toml::table* st = r.table(root, "scenario", "");
  const toml::table& scen = st ? *st : kEmpty;
  r.check_keys(scen, "scenario", {"name", "v0", "t_max", "aircraft_file"}, "scenario key");
  sc.name = r.string(scen, "name", "scenario", std::filesystem::path(path).stem().string());
  sc.v0 = r.number(scen, "v0", "scenario", open_closed(0.0, 200.0), sc.v0);
  sc.t_max = r.number(scen, "t_max", "scenario", open_closed(0.0, 86400.0), sc.t_max);

  // Reference aircraft file, then the scenario's overrides.
  std::string aircraft_file = abs_plant::reference_aircraft_path();
  if (scen.get("aircraft_file")) {
    const std::filesystem::path rel = r.string(scen, "aircraft_file", "scenario", "");
    aircraft_file = (rel.is_absolute() ? rel : std::filesystem::path(path).parent_path() / rel).string();
  }
  sc.aircraft_file = aircraft_file;
  if (!std::ifstream(aircraft_file)) r.fail("scenario.aircraft_file", "cannot open aircraft file " + aircraft_file);
  read_reference_aircraft(aircraft_file, sc.aircraft);
  if (const toml::table* t = r.table(root, "aircraft", "")) read_aircraft(r, *t, sc.aircraft);
  sc.pilot.demand_pa = sc.aircraft.p_max;
}

// [[runway]]: the segments, from 0 m at increasing positions
void read_runways(const Reader& r, const toml::table& root, Scenario& sc) {
  if (const toml::node* n = root.get("runway")) {
    const toml::array* arr = n->as_array();
    if (!arr || arr->empty())
      r.fail("runway", std::string("expected an array of tables ([[runway]]), got ") +
                           (arr ? "an empty array" : type_name(n->type())));
    sc.runway.clear();
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::table* t = (*arr)[i].as_table();
      if (!t) r.fail("runway[" + std::to_string(i) + "]", "expected a table ([[runway]])");
      sc.runway.push_back(read_segment(r, *t, i));
    }
    if (sc.runway.front().from_m != 0.0)
      r.fail("runway[0].from", "the first segment must start at 0 m, got " + num(sc.runway.front().from_m));
    for (std::size_t i = 1; i < sc.runway.size(); ++i)
      if (!(sc.runway[i].from_m > sc.runway[i - 1].from_m))
        r.fail("runway[" + std::to_string(i) + "].from",
               "segments must start at increasing positions: " + num(sc.runway[i].from_m) + " m is not greater than " +
                   num(sc.runway[i - 1].from_m) + " m");
  }
}

// [controller] parameters: the BCU parameter file, relative to the scenario
// (default: the reference), and the defaults it gives the overrides
void read_bcu_file(const Reader& r, const toml::table* t, const std::string& path, Scenario& sc) {
  ControllerConfig& cc = sc.controller;
  cc.parameters = reference_bcu_params_path();
  if (t && t->get("parameters")) {
    const std::filesystem::path rel = r.string(*t, "parameters", "controller", "");
    cc.parameters = (rel.is_absolute() ? rel : std::filesystem::path(path).parent_path() / rel).string();
  }
  if (!std::ifstream(cc.parameters))
    r.fail("controller.parameters", "cannot open BCU parameter file " + cc.parameters);
  cc.file = load_bcu_config(cc.parameters);
  cc.algorithm = cc.file.algorithm;
  cc.lambda_auto = cc.file.lambda_auto;
  cc.lambda_d = cc.file.lambda_d;
  cc.lambda_p = cc.file.lambda_p;
}

// [controller]: the BCU's parameter file and the scenario's overrides of it
void read_controller(const Reader& r, const toml::table& root, const std::string& path, Scenario& sc) {
  const toml::table* t = r.table(root, "controller", "");
  read_bcu_file(r, t, path, sc);
  ControllerConfig& cc = sc.controller;
  if (t) {
    std::vector<std::string> allowed = {"parameters", "algorithm", "n_wheels", "lambda_d", "lambda_p",
                                        "declared_runway", "mass_error", "brake_gain_error", "wheel_radius_error"};
    allowed.insert(allowed.end(), controller_number_keys().begin(), controller_number_keys().end());
    r.check_keys(*t, "controller", allowed, "controller key");
    cc.algorithm = r.choice(*t, "algorithm", "controller", controller_algorithms(), cc.algorithm);
    cc.n_wheels = static_cast<int>(r.integer(*t, "n_wheels", "controller", 1, kMaxWheels, 0));
    if (t->get("declared_runway"))
      cc.declared_runway = r.choice(*t, "declared_runway", "controller", {"dry", "wet", "icy"}, "");
    read_slip_reference(r, *t, "controller", cc.lambda_auto, cc.lambda_d, cc.lambda_p);
    for (const auto& key : controller_number_keys())
      if (t->get(key)) cc.numbers[key] = r.finite_number(*t, key, "controller");
    const Range mismatch{-0.2, 0.2, false, false};
    cc.mass_error = r.number(*t, "mass_error", "controller", mismatch, 0.0);
    if (t->get("brake_gain_error"))
      cc.brake_gain_error = r.number(*t, "brake_gain_error", "controller", mismatch, 0.0);
    // a tyre's rolling radius is known to a few percent: beyond 5 % the slip
    // the BCU computes is off by more than its reference (docs/scenarios.md)
    if (t->get("wheel_radius_error"))
      cc.wheel_radius_error = r.number(*t, "wheel_radius_error", "controller", Range{-0.05, 0.05, false, false}, 0.0);
  }
}

// [sensors]
void read_sensors(const Reader& r, const toml::table& root, Scenario& sc) {
  if (const toml::table* t = r.table(root, "sensors", "")) {
    r.check_keys(*t, "sensors", {"seed", "wheel_speed", "ground_speed", "pressure", "accel"}, "sensor key");
    sc.sensors.seed = static_cast<std::uint64_t>(
        r.integer(*t, "seed", "sensors", 0, std::numeric_limits<long long>::max(), 1));
    read_channel(r, *t, "wheel_speed", sc.sensors.wheel_speed);
    read_channel(r, *t, "ground_speed", sc.sensors.ground_speed);
    read_channel(r, *t, "pressure", sc.sensors.pressure);
    read_channel(r, *t, "accel", sc.sensors.accel);
  }
}

// [simulation]
void read_simulation(const Reader& r, const toml::table& root, Scenario& sc) {
  if (const toml::table* t = r.table(root, "simulation", "")) {
    r.check_keys(*t, "simulation", {"bcu_period_s", "substeps"}, "simulation key");
    sc.simulation.bcu_period_s = r.number(*t, "bcu_period_s", "simulation", open_closed(0.0, 0.1), 0.001);
    sc.simulation.substeps = static_cast<int>(r.integer(*t, "substeps", "simulation", 1, 256, 4));
  }
}

// [pilot]: the demand or its profile, and the caution response
void read_pilot(const Reader& r, const toml::table& root, Scenario& sc) {
  if (const toml::table* t = r.table(root, "pilot", "")) {
    r.check_keys(*t, "pilot", {"demand_pa", "apply_time_s", "profile", "caution_response"}, "pilot key");
    if (const toml::table* c = r.table(*t, "caution_response", "pilot")) {
      r.check_keys(*c, "pilot.caution_response", {"reaction_s", "release_s", "max_demand_pa"},
                   "pilot.caution_response key");
      sc.pilot.caution_reaction_s = r.number(*c, "reaction_s", "pilot.caution_response", closed(0.0, 10.0), 1.0);
      sc.pilot.caution_release_s = r.number(*c, "release_s", "pilot.caution_response", closed(0.0, 10.0), 0.5);
      sc.pilot.caution_max_demand_pa =
          r.number(*c, "max_demand_pa", "pilot.caution_response", closed(0.0, sc.aircraft.p_max), -1.0);
    }
    sc.pilot.demand_pa = r.number(*t, "demand_pa", "pilot", closed(0.0, sc.aircraft.p_max), sc.aircraft.p_max);
    sc.pilot.apply_time_s = r.number(*t, "apply_time_s", "pilot", closed(0.0, sc.t_max), 0.0);
    if (t->get("profile")) {
      for (const char* other : {"demand_pa", "apply_time_s"})
        if (t->get(other))
          r.fail("pilot.profile", std::string("not allowed together with pilot.") + other +
                                      " (the profile replaces demand_pa and apply_time_s)");
      sc.pilot.profile = read_profile(r, *t->get("profile"), sc.aircraft.p_max);
    }
  }
}

// [[fault]] (docs/scenarios.md)
void read_faults(const Reader& r, const toml::table& root, Scenario& sc) {
  if (const toml::node* n = root.get("fault")) {
    const toml::array* arr = n->as_array();
    if (!arr) r.fail("fault", std::string("expected an array of tables ([[fault]]), got ") + type_name(n->type()));
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::table* t = (*arr)[i].as_table();
      if (!t) r.fail("fault[" + std::to_string(i) + "]", "expected a table ([[fault]])");
      sc.faults.push_back(read_fault(r, *t, i, sc));
    }
  }
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  const Reader r{path};
  r.check_keys(root, "", kTopLevel, "table");

  Scenario sc = reference_scenario();
  sc.source_path = path;
  read_scenario_and_aircraft(r, root, path, sc);
  read_runways(r, root, sc);
  read_controller(r, root, path, sc);
  read_sensors(r, root, sc);
  read_simulation(r, root, sc);
  read_pilot(r, root, sc);
  read_faults(r, root, sc);
  return sc;
}

}  // namespace abs_hil
