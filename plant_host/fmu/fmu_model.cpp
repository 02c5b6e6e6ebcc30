#include "fmu_model.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace abs_fmu {

namespace {

using abs_plant::kMaxWheels;

constexpr double kInt32Max = 2147483647.0;

// What each [aircraft] key means (plant_host/params/reference_aircraft.toml), and
// its unit in Modelica's unit syntax, which FMI tools read.
struct AircraftText {
  const char* key;
  const char* unit;
  const char* description;
};
constexpr AircraftText kAircraftText[] = {
    {"mass", "kg", "aircraft mass m"},
    {"g", "m/s2", "gravitational acceleration"},
    {"rho", "kg/m3", "air density"},
    {"cy", "1", "lift coefficient C_y in ground-roll attitude"},
    {"sy", "m2", "lift reference area S_y"},
    {"cx", "1", "drag coefficient C_x"},
    {"sx", "m2", "drag reference area S_x"},
    {"ti", "N", "residual (idle) thrust at V = 0, T_i"},
    {"kt", "N.s/m", "thrust change with speed k_t (T_0 = T_i + k_t V)"},
    {"mu_r", "1", "nose wheel rolling friction coefficient"},
    {"a", "m", "main gear to CG (horizontal)"},
    {"b", "m", "nose gear to CG (horizontal)"},
    {"hc", "m", "CG height above the runway h_c"},
    {"ht", "m", "thrust line above the CG h_t"},
    {"wheel_radius", "m", "rolling radius R_g"},
    {"wheel_inertia", "kg.m2", "wheel + rotating brake parts inertia J_w"},
    {"wheel_damping", "N.m.s", "bearing damping B_w"},
    {"kb", "N.m/Pa", "brake torque gain K_b (T_b = K_b P)"},
    {"cb", "Pa/m", "clamp pressure per metre of screw travel c_b (P = c_b x)"},
    {"l0", "m/rev", "ball-screw lead through the gear L_0, m per motor revolution"},
    {"w_max", "rad/s", "EMA motor speed limit"},
    {"p_max", "Pa", "maximum brake pressure P_max (screw stroke p_max / cb)"},
    {"tau_m", "s", "EMAC speed-loop time constant"},
    {"stop_speed", "m/s", "the stop counts as complete below this ground speed (output stopped)"},
};

const AircraftText& aircraft_text(const std::string& key) {
  for (const AircraftText& t : kAircraftText)
    if (key == t.key) return t;
  throw std::logic_error("abs_fmu: aircraft key " + key + " has no description in fmu_model.cpp");
}

struct Builder {
  std::vector<Variable> v;

  Variable& add(std::string name, Type type, Causality c, std::string unit, std::string desc) {
    Variable x;
    x.name = std::move(name);
    x.vr = static_cast<unsigned>(v.size());
    x.type = type;
    x.causality = c;
    x.unit = std::move(unit);
    x.description = std::move(desc);
    v.push_back(std::move(x));
    return v.back();
  }
  void param(std::string name, Type type, std::string unit, std::string desc, double start, double lo, double hi,
             bool lo_open = false, bool hi_open = false) {
    Variable& x = add(std::move(name), type, Causality::parameter, std::move(unit), std::move(desc));
    x.start = start;
    x.has_range = true;
    x.lo = lo;
    x.hi = hi;
    x.lo_open = lo_open;
    x.hi_open = hi_open;
  }
  void out(std::string name, Type type, std::string unit, std::string desc, std::function<double(const Snapshot&)> f,
           int wheel = -1) {
    Variable& x = add(std::move(name), type, Causality::output, std::move(unit), std::move(desc));
    x.get = std::move(f);
    x.wheel = wheel;
  }
};

std::string wheel_name(const char* stem, int w) { return std::string(stem) + "_" + std::to_string(w); }

std::vector<Variable> make_variables() {
  Builder b;
  const abs_plant::AircraftParams ref;  // field defaults = plant_host/params/reference_aircraft.toml
  const abs_plant::PlantConfig sc0;
  const abs_plant::TyreModel tyre0;     // Burckhardt dry, Magic Formula B C D E defaults

  // ---- parameters: the reference aircraft (docs/parameters.md) ----
  for (const auto& k : abs_plant::aircraft_keys()) {
    const AircraftText& t = aircraft_text(k.key);
    b.param(k.key, Type::real, t.unit, std::string("aircraft: ") + t.description, ref.*(k.field), k.lo, k.hi,
            k.lo_open, k.hi_open);
  }
  b.param("n_wheels", Type::integer, "", "aircraft: main wheels, one EMA brake each (inputs/outputs of wheels >= n_wheels are unused, read 0)",
          ref.n_wheels, 1, kMaxWheels);
  b.param("v0", Type::real, "m/s", "ground speed at brake application (t = 0), wheels free rolling", sc0.v0, 0.0,
          200.0, true, false);
  b.param("substeps", Type::integer, "", "minimum RK4 sub-steps per communication step (the plant adds more when stiff)",
          sc0.simulation.substeps, 1, 256);

  // ---- parameters: the runway ----
  b.param("runway", Type::integer, "",
          "runway: 1 dry asphalt, 2 wet asphalt, 3 ice (Table 1 as Burckhardt), 0 custom (tyre_model and its coefficients)",
          kRunwayDry, 0, 3);
  b.param("tyre_model", Type::integer, "", "custom runway only: 0 burckhardt, 1 pacejka, 2 paper_literal (docs/tyre-models.md)",
          kTyreBurckhardt, 0, 2);
  b.param("tyre_c1", Type::real, "1", "custom Burckhardt c1", tyre0.c1, 0.0, 5.0, true, false);
  b.param("tyre_c2", Type::real, "1", "custom Burckhardt c2", tyre0.c2, 0.0, 1000.0, true, false);
  b.param("tyre_c3", Type::real, "1", "custom Burckhardt c3", tyre0.c3, 0.0, 5.0);
  b.param("tyre_B", Type::real, "1", "custom Magic Formula B (pacejka, paper_literal)", tyre0.B, 0.0, 1000.0, true, false);
  b.param("tyre_C", Type::real, "1", "custom Magic Formula C (pacejka, paper_literal)", tyre0.C, 0.0, 5.0, true, false);
  b.param("tyre_D", Type::real, "1", "custom Magic Formula D (pacejka, paper_literal)", tyre0.D, 0.0, 5.0, true, false);
  b.param("tyre_E", Type::real, "1", "custom Magic Formula E (pacejka)", tyre0.E, -10.0, 1.0);

  // ---- parameters: the sensor models ([sensors] of docs/scenarios.md) ----
  struct Channel {
    const char* name;
    const char* unit;
  };
  for (const Channel& c : {Channel{"wheel_speed", "rad/s"}, Channel{"ground_speed", "m/s"}, Channel{"pressure", "Pa"},
                           Channel{"accel", "m/s2"}}) {
    const std::string n = c.name;
    b.param(n + "_noise_std", Type::real, c.unit, n + " sensor: Gaussian noise standard deviation", 0.0, 0.0, 1e12);
    b.param(n + "_quant_step", Type::real, c.unit, n + " sensor: quantisation step (0 = none)", 0.0, 0.0, 1e12);
    b.param(n + "_delay_periods", Type::integer, "", n + " sensor: delay in communication steps", 0, 0,
            abs_plant::kMaxSensorDelay);
    b.param(n + "_dropout", Type::real, "1", n + " sensor: probability per step that the reading is invalid", 0.0, 0.0,
            1.0, false, true);
  }
  b.param("sensor_seed", Type::integer, "", "seed of the sensor noise and dropout random stream", 1, 0, kInt32Max);

  // ---- inputs ----
  for (int w = 0; w < kMaxWheels; ++w) {
    Variable& x = b.add(wheel_name("motor_cmd", w), Type::real, Causality::input, "rad/s",
                        "motor-speed command held by wheel " + std::to_string(w) +
                            "'s EMAC over the step (clamped to +-w_max; non-finite: rejected, the last one held)");
    x.start = 0.0;
  }
  b.add("pedal_demand", Type::real, Causality::input, "Pa",
        "pilot pedal demand, passed to the sensor_brake_demand output (what the BCU reads)").start = 0.0;

  // ---- outputs: the aircraft ----
  b.out("V", Type::real, "m/s", "aircraft ground speed", [](const Snapshot& s) { return s.st.V; });
  b.out("distance", Type::real, "m", "distance from brake application", [](const Snapshot& s) { return s.st.s; });
  b.out("ax", Type::real, "m/s2", "aircraft acceleration dV/dt", [](const Snapshot& s) { return s.st.ax; });
  b.out("nose_load", Type::real, "N", "nose wheel load", [](const Snapshot& s) { return s.st.N_n; });
  b.out("lift", Type::real, "N", "aerodynamic lift", [](const Snapshot& s) { return s.st.lift; });
  b.out("drag", Type::real, "N", "aerodynamic drag", [](const Snapshot& s) { return s.st.drag; });
  b.out("thrust", Type::real, "N", "residual thrust", [](const Snapshot& s) { return s.st.thrust; });
  // ---- outputs: per wheel ----
  for (int w = 0; w < kMaxWheels; ++w) {
    const auto k = static_cast<std::size_t>(w);
    const std::string ws = " of wheel " + std::to_string(w);
    b.out(wheel_name("wheel_speed", w), Type::real, "rad/s", "wheel angular speed" + ws,
          [k](const Snapshot& s) { return s.st.wheel[k].w; }, w);
    b.out(wheel_name("slip", w), Type::real, "1", "longitudinal slip (V - R w) / max(V, 0.5 m/s)" + ws,
          [k](const Snapshot& s) { return s.st.wheel[k].slip; }, w);
    b.out(wheel_name("mu", w), Type::real, "1", "tyre-runway friction coefficient" + ws,
          [k](const Snapshot& s) { return s.st.wheel[k].mu; }, w);
    b.out(wheel_name("friction_force", w), Type::real, "N", "tyre friction force mu N" + ws,
          [k](const Snapshot& s) { return s.st.wheel[k].F_f; }, w);
    b.out(wheel_name("wheel_load", w), Type::real, "N", "vertical load" + ws,
          [k](const Snapshot& s) { return s.st.wheel[k].N_m; }, w);
    b.out(wheel_name("pressure", w), Type::real, "Pa", "brake clamp pressure c_b x" + ws,
          [k](const Snapshot& s) { return s.st.wheel[k].P; }, w);
    b.out(wheel_name("motor_speed", w), Type::real, "rad/s", "EMA motor speed reached by the EMAC" + ws,
          [k](const Snapshot& s) { return s.st.wheel[k].w_act; }, w);
  }
  // ---- outputs: the sensor readings at the communication point ----
  for (int w = 0; w < kMaxWheels; ++w) {
    const auto k = static_cast<std::size_t>(w);
    b.out(wheel_name("sensor_wheel_speed", w), Type::real, "rad/s", "wheel speed sensor reading",
          [k](const Snapshot& s) { return s.r.wheel_speed_radps[k]; }, w);
    b.out(wheel_name("sensor_wheel_speed_valid", w), Type::boolean, "", "wheel speed reading valid",
          [k](const Snapshot& s) { return s.r.wheel_speed_valid[k] ? 1.0 : 0.0; }, w);
  }
  for (int w = 0; w < kMaxWheels; ++w) {
    const auto k = static_cast<std::size_t>(w);
    b.out(wheel_name("sensor_pressure", w), Type::real, "Pa", "brake pressure sensor reading",
          [k](const Snapshot& s) { return s.r.pressure_pa[k]; }, w);
    b.out(wheel_name("sensor_pressure_valid", w), Type::boolean, "", "brake pressure reading valid",
          [k](const Snapshot& s) { return s.r.pressure_valid[k] ? 1.0 : 0.0; }, w);
  }
  b.out("sensor_ground_speed", Type::real, "m/s", "ground speed sensor reading",
        [](const Snapshot& s) { return s.r.ground_speed_mps; });
  b.out("sensor_ground_speed_valid", Type::boolean, "", "ground speed reading valid",
        [](const Snapshot& s) { return s.r.ground_speed_valid ? 1.0 : 0.0; });
  b.out("sensor_accel", Type::real, "m/s2", "longitudinal accelerometer reading",
        [](const Snapshot& s) { return s.r.accel_mps2; });
  b.out("sensor_accel_valid", Type::boolean, "", "accelerometer reading valid",
        [](const Snapshot& s) { return s.r.accel_valid ? 1.0 : 0.0; });
  b.out("sensor_brake_demand", Type::real, "Pa", "pedal demand as the BCU reads it (= pedal_demand)",
        [](const Snapshot& s) { return s.pedal_demand; });
  b.v.back().feedthrough = true;
  // ---- outputs: status ----
  b.out("stopped", Type::boolean, "", "V below the aircraft's stop_speed",
        [](const Snapshot& s) { return s.st.V < s.plant.config().aircraft.stop_speed ? 1.0 : 0.0; });
  b.out("rejected_commands", Type::integer, "", "non-finite motor commands rejected by the EMACs so far",
        [](const Snapshot& s) { return static_cast<double>(s.plant.rejected_commands()); });
  b.out("substeps_last", Type::integer, "", "RK4 sub-steps used in the last step",
        [](const Snapshot& s) { return static_cast<double>(s.st.substeps_last); });
  return b.v;
}

}  // namespace

std::string real_text(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {  // the shortest of these forms that reads back the same double
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

const std::vector<Variable>& variables() {
  static const std::vector<Variable> v = make_variables();
  return v;
}

unsigned vr_of(const std::string& name) {
  for (const Variable& x : variables())
    if (x.name == name) return x.vr;
  throw std::out_of_range("abs_fmu: no variable " + name);
}

std::string guid() {
  // Two FNV-1a 64 hashes over the table make 128 bits, printed as a UUID.
  std::uint64_t h1 = 0xcbf29ce484222325ull, h2 = 0x84222325cbf29ce4ull;
  auto feed = [&](const std::string& s) {
    for (unsigned char c : s) {
      h1 = (h1 ^ c) * 0x100000001b3ull;
      h2 = (h2 ^ static_cast<unsigned char>(c + 1u)) * 0x100000001b3ull;
    }
    h1 = (h1 ^ 0xffu) * 0x100000001b3ull;
  };
  feed("abs_plant FMI 2.0 co-simulation");
  for (const Variable& x : variables()) {
    feed(x.name);
    feed(std::to_string(static_cast<int>(x.type)) + std::to_string(static_cast<int>(x.causality)) + x.unit);
    feed(real_text(x.start));
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(h1 >> 32),
                static_cast<unsigned>((h1 >> 16) & 0xffffu), static_cast<unsigned>(h1 & 0xffffu),
                static_cast<unsigned>(h2 >> 48), static_cast<unsigned long long>(h2 & 0xffffffffffffull));
  return buf;
}

Model::Model() : vr_demand_(vr_of("pedal_demand")) {
  for (int w = 0; w < kMaxWheels; ++w) vr_cmd_[static_cast<std::size_t>(w)] = vr_of(wheel_name("motor_cmd", w));
  reset();
}

void Model::reset() {
  const auto& vars = variables();
  values_.assign(vars.size(), 0.0);
  for (const Variable& x : vars) values_[x.vr] = x.start;
  plant_.reset();
  readings_ = abs_plant::SensorReadings{};
  warning_.clear();
}

bool Model::set(unsigned vr, double value, std::string& error) {
  warning_.clear();
  const auto& vars = variables();
  if (vr >= vars.size()) {
    error = "no variable with value reference " + std::to_string(vr);
    return false;
  }
  const Variable& x = vars[vr];
  if (x.causality == Causality::output) {
    error = "variable " + x.name + " is an output and cannot be set";
    return false;
  }
  if (x.causality == Causality::parameter) {
    if (plant_) {
      error = "parameter " + x.name + " is fixed: set it before fmi2ExitInitializationMode (or fmi2Reset first)";
      return false;
    }
    const bool ok = std::isfinite(value) && (x.lo_open ? value > x.lo : value >= x.lo) &&
                    (x.hi_open ? value < x.hi : value <= x.hi);
    if (!ok) {
      error = "parameter " + x.name + " = " + real_text(value) + " rejected: allowed " + (x.lo_open ? "(" : "[") +
              real_text(x.lo) + ", " + real_text(x.hi) + (x.hi_open ? ")" : "]") + "; it keeps " + real_text(values_[vr]);
      return false;
    }
    values_[vr] = value;
    return true;
  }
  // inputs
  if (x.name == "pedal_demand" && !std::isfinite(value)) {
    warning_ = "input pedal_demand = " + real_text(value) + " is not finite: ignored, it keeps " + real_text(values_[vr]);
    return true;
  }
  if (!std::isfinite(value))
    warning_ = "input " + x.name + " = " + real_text(value) +
               " is not finite: the EMAC rejects it and holds its last command (counted in rejected_commands)";
  values_[vr] = value;
  return true;
}

bool Model::get(unsigned vr, double& value, std::string& error) {
  const auto& vars = variables();
  if (vr >= vars.size()) {
    error = "no variable with value reference " + std::to_string(vr);
    return false;
  }
  const Variable& x = vars[vr];
  if (x.causality != Causality::output) {
    value = values_[vr];
    return true;
  }
  // Outputs before fmi2ExitInitializationMode: from a plant built for the purpose
  // (deterministic, so the same values as after initialisation).
  std::unique_ptr<abs_plant::Plant> temp;
  abs_plant::Plant* p = plant_.get();
  abs_plant::SensorReadings r = readings_;
  if (!p) {
    abs_plant::PlantConfig sc;
    if (!scenario(sc, error)) return false;
    try {
      temp = std::make_unique<abs_plant::Plant>(sc);
    } catch (const std::exception& e) {
      error = std::string("the plant refuses the parameters: ") + e.what();
      return false;
    }
    p = temp.get();
    r = p->measure();
  }
  const abs_plant::PlantState& st = p->state();
  const int n = st.n_wheels;
  // Wheels beyond n_wheels do not exist: their outputs read 0.
  if (x.wheel >= n) {
    value = 0.0;
    return true;
  }
  value = x.get(Snapshot{*p, st, r, values_[vr_demand_]});
  return true;
}

bool Model::scenario(abs_plant::PlantConfig& sc, std::string& error) const {
  auto val = [&](const char* name) { return values_[vr_of(name)]; };
  auto ival = [&](const char* name) { return static_cast<int>(values_[vr_of(name)]); };
  sc = abs_plant::PlantConfig{};
  sc.name = "fmu";
  for (const auto& k : abs_plant::aircraft_keys()) sc.aircraft.*(k.field) = val(k.key);
  sc.aircraft.n_wheels = ival("n_wheels");
  sc.aircraft.x_max = sc.aircraft.p_max / sc.aircraft.cb;
  sc.v0 = val("v0");
  sc.simulation.substeps = ival("substeps");
  sc.pilot.demand_pa = 0.0;  // the demand is the pedal_demand input

  abs_plant::RunwaySegment seg;
  const int runway = ival("runway");
  try {
    if (runway >= kRunwayDry && runway <= kRunwayIcy) {
      const abs_plant::Table1Surface& row = abs_plant::kTable1[runway - kRunwayDry];
      seg.name = row.name;
      seg.tyre = abs_plant::TyreModel::make_burckhardt(row.c1, row.c2, row.c3);
    } else if (runway == kRunwayCustom) {
      seg.name = "custom";
      switch (ival("tyre_model")) {
        case kTyreBurckhardt:
          seg.tyre = abs_plant::TyreModel::make_burckhardt(val("tyre_c1"), val("tyre_c2"), val("tyre_c3"));
          break;
        case kTyrePacejka:
          seg.tyre = abs_plant::TyreModel::make_pacejka(val("tyre_B"), val("tyre_C"), val("tyre_D"), val("tyre_E"));
          break;
        case kTyrePaperLiteral:
          seg.tyre = abs_plant::TyreModel::make_paper_literal(val("tyre_D"), val("tyre_B"), val("tyre_C"));
          break;
        default:
          error = "tyre_model = " + std::to_string(ival("tyre_model")) + ": allowed 0 burckhardt, 1 pacejka, 2 paper_literal";
          return false;
      }
    } else {
      error = "runway = " + std::to_string(runway) + ": allowed 0 custom, 1 dry, 2 wet, 3 icy";
      return false;
    }
  } catch (const std::invalid_argument& e) {
    error = std::string("runway: ") + e.what();
    return false;
  }
  sc.runway = {seg};

  struct Ch {
    const char* prefix;
    abs_plant::SensorChannelConfig abs_plant::SensorConfig::*field;
  };
  for (const Ch& c : {Ch{"wheel_speed", &abs_plant::SensorConfig::wheel_speed},
                      Ch{"ground_speed", &abs_plant::SensorConfig::ground_speed},
                      Ch{"pressure", &abs_plant::SensorConfig::pressure}, Ch{"accel", &abs_plant::SensorConfig::accel}}) {
    const std::string p = c.prefix;
    abs_plant::SensorChannelConfig& ch = sc.sensors.*(c.field);
    ch.noise_std = val((p + "_noise_std").c_str());
    ch.quant_step = val((p + "_quant_step").c_str());
    ch.delay_periods = ival((p + "_delay_periods").c_str());
    ch.dropout = val((p + "_dropout").c_str());
  }
  sc.sensors.seed = static_cast<std::uint64_t>(ival("sensor_seed"));
  return true;
}

bool Model::initialize(std::string& error) {
  abs_plant::PlantConfig sc;
  if (!scenario(sc, error)) return false;
  try {
    plant_ = std::make_unique<abs_plant::Plant>(sc);
    readings_ = plant_->measure();
  } catch (const std::exception& e) {
    plant_.reset();
    error = std::string("the plant refuses the parameters: ") + e.what();
    return false;
  }
  return true;
}

bool Model::do_step(double t, double h, std::string& error) {
  if (!plant_) {
    error = "fmi2DoStep before fmi2ExitInitializationMode";
    return false;
  }
  if (!std::isfinite(h) || !(h > 0.0)) {
    error = "communication step size " + real_text(h) + " rejected: it must be finite and > 0";
    return false;
  }
  const double now = plant_->state().t;
  if (!std::isfinite(t) || std::fabs(t - now) > 1e-9 * std::max(1.0, std::fabs(now))) {
    error = "currentCommunicationPoint " + real_text(t) + " is not the FMU's time " + real_text(now) +
            " (the FMU cannot go back or skip: canGetAndSetFMUstate is false)";
    return false;
  }
  try {
    const int n = plant_->state().n_wheels;
    for (int w = 0; w < n; ++w) plant_->set_motor_command(w, values_[vr_cmd_[static_cast<std::size_t>(w)]]);
    plant_->step(h);
    readings_ = plant_->measure();
  } catch (const std::exception& e) {
    error = std::string("the plant failed: ") + e.what();
    return false;
  }
  return true;
}

}  // namespace abs_fmu
