// BCU parameter files (hil/include/abs_hil/bcu_config.hpp, docs/bcu-params.md).
#include "abs_hil/bcu_config.hpp"

#include <charconv>
#include <optional>
#include <cstdio>

#include "abs_hil/controller_keys.hpp"
#include "toml_reader.hpp"

namespace abs_hil {

namespace {

const std::vector<std::string> kTopLevel = {"algorithm", "n_wheels", "period_s", "declared_runway", "lambda_d",
                                            "lambda_p",  "model",    "limits",   "gains",           "test_hooks"};
const std::vector<std::string> kRunways = {"dry", "wet", "icy"};

std::vector<std::string> algorithm_names() {
  std::vector<std::string> v;
  for (int k = 0; k < static_cast<int>(ABS_ALG_COUNT); ++k) v.emplace_back(abs_algorithm_name(static_cast<abs_algorithm_t>(k)));
  return v;
}

std::vector<std::string> keys_of(const char* table) {
  std::vector<std::string> v;
  for (const BcuModelKey& k : bcu_model_keys())
    if (std::string(k.table) == table) v.emplace_back(k.key);
  return v;
}

float* field(abs_bcu_params_t& p, const BcuModelKey& k) { return k.top ? &(p.*k.top) : &(p.model.*k.model); }

// The shortest text that reads back to the same value.
template <typename T>
std::string shortest(T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // a TOML float, not an integer
  return s;
}

void read_model(const Reader& r, const toml::table& root, BcuConfig& c) {
  for (const char* name : {"model", "limits"}) {
    const toml::table* t = r.table(root, name, "");
    if (!t) continue;
    r.check_keys(*t, name, keys_of(name), (std::string(name) + " key").c_str());
    for (const BcuModelKey& k : bcu_model_keys())
      if (std::string(k.table) == name && t->get(k.key))
        c.model[k.key] = r.number(*t, k.key, name, Range{k.lo, k.hi, true, false}, 0.0);
  }
}

void read_gains_and_hooks(const Reader& r, const toml::table& root, BcuConfig& c) {
  if (const toml::table* t = r.table(root, "gains", "")) {
    std::vector<std::string> names;
    for (const ControllerKey& k : controller_keys()) names.emplace_back(k.key);
    r.check_keys(*t, "gains", names, "gain");
    for (const std::string& k : names)
      if (t->get(k)) {
        c.gains[k] = r.finite_number(*t, k, "gains");
        check_bcu_gain(k, c.gains[k], c.period_s, r.file, "gains." + k);
      }
  }
  if (const toml::table* t = r.table(root, "test_hooks", "")) {
    r.check_keys(*t, "test_hooks", {"restart_at_s"}, "test hook");
    if (const toml::node* n = t->get("restart_at_s")) {
      const toml::array* a = n->as_array();
      if (!a) r.fail("test_hooks.restart_at_s", std::string("expected an array of times, got ") + type_name(n->type()));
      for (std::size_t i = 0; i < a->size(); ++i) {
        const std::optional<double> v = (*a)[i].value<double>();
        if (!v || !(*v >= 0.0 && *v <= 86400.0))
          r.fail("test_hooks.restart_at_s", "element " + std::to_string(i) + ": expected a time in [0, 86400] s");
        c.restart_at_s.push_back(*v);
      }
    }
  }
}

abs_tyre_params_t declared_tyre(const std::string& d) {
  return d == "wet" ? abs_tyre_wet_asphalt() : d == "icy" ? abs_tyre_ice() : abs_tyre_dry_asphalt();
}

}  // namespace

const std::vector<BcuModelKey>& bcu_model_keys() {
  using P = abs_bcu_params_t;
  using M = abs_bcu_model_t;
  static const std::vector<BcuModelKey> keys = {
      {"model", "mass_kg", nullptr, &M::mass_kg, 0.0, 1.0e6, "aircraft mass, kg (the flight's: the rig tells it)"},
      {"model", "g_mps2", nullptr, &M::g_mps2, 0.0, 100.0, "gravitational acceleration, m/s^2"},
      {"model", "rho", nullptr, &M::rho, 0.0, 10.0, "air density, kg/m^3"},
      {"model", "cy", nullptr, &M::cy, 0.0, 10.0, "lift coefficient"},
      {"model", "sy_m2", nullptr, &M::sy_m2, 0.0, 1.0e4, "lift reference area, m^2"},
      {"model", "cx", nullptr, &M::cx, 0.0, 10.0, "drag coefficient"},
      {"model", "sx_m2", nullptr, &M::sx_m2, 0.0, 1.0e4, "drag reference area, m^2"},
      {"model", "a_m", nullptr, &M::a_m, 0.0, 100.0, "main gear to CG, m (the flight's)"},
      {"model", "b_m", nullptr, &M::b_m, 0.0, 100.0, "nose gear to CG, m (the flight's)"},
      {"model", "hc_m", nullptr, &M::hc_m, 0.0, 100.0, "CG height, m (the flight's)"},
      {"model", "wheel_radius_m", nullptr, &M::wheel_radius_m, 0.0, 10.0, "rolling radius, m"},
      {"model", "wheel_inertia", nullptr, &M::wheel_inertia, 0.0, 1.0e4, "wheel inertia, kg m^2"},
      {"model", "wheel_damping", nullptr, &M::wheel_damping, 0.0, 1.0e4, "bearing damping, N m s"},
      {"model", "kb", nullptr, &M::kb, 0.0, 1.0, "brake torque gain, N m/Pa"},
      {"model", "cb", nullptr, &M::cb, 0.0, 1.0e12, "clamp pressure per metre of screw travel, Pa/m"},
      {"model", "l0", nullptr, &M::l0, 0.0, 1.0, "screw lead through the gear, m per motor revolution"},
      {"limits", "p_max_pa", &P::p_max_pa, nullptr, 0.0, 1.0e9, "maximum brake pressure, Pa"},
      {"limits", "u_max_radps", &P::u_max_radps, nullptr, 0.0, 1.0e5, "EMA motor speed limit, rad/s"},
  };
  return keys;
}

std::string reference_bcu_params_path() { return ABS_BCU_REFERENCE_PARAMS; }

abs_algorithm_t bcu_algorithm(const std::string& name, const std::string& file, const std::string& key) {
  abs_algorithm_t alg;
  if (!abs_algorithm_from_name(name.c_str(), &alg))
    throw ConfigError(file, key, "unknown algorithm '" + name + "' (" + join(algorithm_names()) + ")");
  return alg;
}

void check_bcu_gain(const std::string& key, double v, double dt_s, const std::string& file,
                    const std::string& blame_key) {
  const ControllerKey* k = find_controller_key(key);
  if (!k) throw ConfigError(file, blame_key, "not a firmware parameter");
  const double lo = k->lo_for(dt_s);
  if (!(v >= lo && v <= k->hi)) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "must be in [%g, %g], got %g", lo, k->hi, v);
    throw ConfigError(file, blame_key, buf);
  }
}

BcuConfig load_bcu_config(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  const Reader r{path};
  r.check_keys(root, "", kTopLevel, "key");
  BcuConfig c;
  c.source = path;
  c.algorithm = r.choice(root, "algorithm", "", algorithm_names(), c.algorithm);
  c.n_wheels = static_cast<int>(r.integer(root, "n_wheels", "", 1, ABS_MAX_WHEELS, c.n_wheels));
  c.period_s = r.number(root, "period_s", "", open_closed(0.0, 0.1), c.period_s);
  c.declared_runway = r.choice(root, "declared_runway", "", kRunways, c.declared_runway);
  read_slip_reference(r, root, "", c.lambda_auto, c.lambda_d, c.lambda_p);
  read_model(r, root, c);
  read_gains_and_hooks(r, root, c);
  return c;
}

std::string bcu_config_text(const BcuConfig& c, const std::string& header_comment) {
  abs_bcu_params_t defaults;
  abs_bcu_default_params(&defaults, bcu_algorithm(c.algorithm, c.source, "algorithm"));
  std::string s = "# " + header_comment + "\n";
  s += "algorithm = \"" + c.algorithm + "\"\n";
  s += "n_wheels = " + std::to_string(c.n_wheels) + "\n";
  s += "period_s = " + shortest(c.period_s) + "\n";
  s += "declared_runway = \"" + c.declared_runway + "\"\n";
  if (c.lambda_auto) s += "lambda_d = \"auto\"\n";
  else s += "lambda_d = " + shortest(c.lambda_d) + "\nlambda_p = " + shortest(c.lambda_p) + "\n";
  for (const char* name : {"model", "limits"}) {
    s += std::string("\n[") + name + "]\n";
    for (const BcuModelKey& k : bcu_model_keys()) {
      if (std::string(k.table) != name) continue;
      const auto it = c.model.find(k.key);
      s += std::string(k.key) + " = " + (it != c.model.end() ? shortest(it->second) : shortest(*field(defaults, k))) +
           "  # " + k.meaning + "\n";
    }
  }
  if (!c.gains.empty()) {
    s += "\n[gains]\n";
    for (const auto& [k, v] : c.gains) s += k + " = " + shortest(v) + "\n";
  }
  if (!c.restart_at_s.empty()) {
    s += "\n[test_hooks]\nrestart_at_s = [";
    for (std::size_t i = 0; i < c.restart_at_s.size(); ++i) s += (i ? ", " : "") + shortest(c.restart_at_s[i]);
    s += "]\n";
  }
  return s;
}

abs_bcu_params_t bcu_firmware_params(const BcuConfig& c, const std::string& refusal_key) {
  const abs_algorithm_t alg = bcu_algorithm(c.algorithm, c.source, "algorithm");
  abs_bcu_params_t p{};  // padding zeroed too: the PIL parameter frames carry the bytes
  abs_bcu_default_params(&p, alg);
  p.n_wheels = static_cast<uint16_t>(c.n_wheels);
  for (const BcuModelKey& k : bcu_model_keys()) {
    const auto it = c.model.find(k.key);
    if (it != c.model.end()) *field(p, k) = static_cast<float>(it->second);
  }
  p.model.tyre = declared_tyre(c.declared_runway);
  p.pid.out_max = p.p_max_pa;
  p.lambda_d = static_cast<float>(c.lambda_d);
  p.lambda_p = static_cast<float>(c.lambda_p);
  p.lambda_auto = c.lambda_auto;
  for (const auto& [k, v] : c.gains) {
    check_bcu_gain(k, v, c.period_s, c.source, "gains." + k);
    apply_controller_key(*find_controller_key(k), p, v, alg == ABS_ALG_QLF, c.period_s);
  }
  abs_bcu_t probe;
  if (!abs_bcu_init(&probe, &p))
    throw ConfigError(c.source, refusal_key,
                      "the firmware refused this parameter set (see docs/control-law.md for the valid ranges)");
  return p;
}

BcuProcessSetup bcu_process_setup(const std::string& path, const std::string& algorithm,
                                  const std::map<std::string, double>& sets) {
  BcuProcessSetup s;
  s.config = load_bcu_config(path);
  if (!algorithm.empty()) {
    bcu_algorithm(algorithm, "--algorithm", "");
    s.config.algorithm = algorithm;
  }
  for (const auto& [k, v] : sets) {
    check_bcu_gain(k, v, s.config.period_s, path, "--set " + k);
    s.config.gains[k] = v;
  }
  s.params = bcu_firmware_params(s.config);
  for (double t : s.config.restart_at_s) s.restarts.push_back({false, t, 0.0});
  return s;
}

}  // namespace abs_hil
