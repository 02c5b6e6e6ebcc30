// BCU parameter files (hil/include/abs_hil/bcu_config.hpp, docs/bcu-params.md):
// the reference file against the firmware's built-in set and the reference
// aircraft; every scenario's resolved file read back to the parameter set abs-sim
// uses, bit for bit; what a scenario overrides and what it never gives the BCU
// (the runway's truth); every refusal naming its file and key.
// Verifies: HIL-3
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "abs_hil/bcu_config.hpp"
#include "abs_hil/bcu_params.hpp"
#include "abs_hil/scenario.hpp"

namespace {

namespace fs = std::filesystem;
using abs_hil::BcuConfig;
using abs_hil::ConfigError;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("abs_bcu_config_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// The files of this run go with it (one directory per process).
class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("abs_bcu_config_" + std::to_string(::getpid())), ec);
  }
};
const ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

bool same_params(const abs_bcu_params_t& a, const abs_bcu_params_t& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The error's file and key, or "" when nothing is thrown.
template <typename F>
std::string refusal(F f, std::string* message = nullptr) {
  try {
    f();
  } catch (const ConfigError& e) {
    if (message) *message = e.what();
    return e.key();
  }
  return "";
}

TEST(BcuConfig, ReferenceFileIsTheBuiltInSet) {
  const BcuConfig file = abs_hil::load_bcu_config(abs_hil::reference_bcu_params_path());
  EXPECT_EQ(file.algorithm, "nsmcr");
  EXPECT_EQ(file.declared_runway, "dry");
  EXPECT_EQ(file.model.size(), abs_hil::bcu_model_keys().size()) << "the reference file states every model value";
  EXPECT_TRUE(same_params(abs_hil::bcu_firmware_params(file), abs_hil::bcu_firmware_params(BcuConfig{})));
  // ... and the built-in set is the firmware's own default
  abs_bcu_params_t fw{};
  abs_bcu_default_params(&fw, ABS_ALG_NSMCR);
  fw.pid.out_max = fw.p_max_pa;
  EXPECT_TRUE(same_params(abs_hil::bcu_firmware_params(BcuConfig{}), fw));
}

TEST(BcuConfig, ReferenceModelIsTheReferenceAircraft) {
  const BcuConfig file = abs_hil::load_bcu_config(abs_hil::reference_bcu_params_path());
  const abs_plant::AircraftParams a = abs_hil::load_scenario(write_temp("empty.toml", "\n")).aircraft;
  const std::vector<std::pair<const char*, double>> expect = {
      {"mass_kg", a.mass}, {"g_mps2", a.g}, {"rho", a.rho}, {"cy", a.cy}, {"sy_m2", a.sy}, {"cx", a.cx},
      {"sx_m2", a.sx}, {"a_m", a.a}, {"b_m", a.b}, {"hc_m", a.hc}, {"wheel_radius_m", a.wheel_radius},
      {"wheel_inertia", a.wheel_inertia}, {"wheel_damping", a.wheel_damping}, {"kb", a.kb}, {"cb", a.cb},
      {"l0", a.l0}, {"p_max_pa", a.p_max}, {"u_max_radps", a.w_max}};
  ASSERT_EQ(expect.size(), abs_hil::bcu_model_keys().size());
  for (const auto& [k, v] : expect) EXPECT_EQ(file.model.at(k), v) << k;
  EXPECT_EQ(file.n_wheels, a.n_wheels);
}

// What abs-bcu is started with (abs-plant --write-bcu-params) is, read back, the
// set abs-sim runs, for every scenario of the project.
TEST(BcuConfig, EveryScenariosFileReadsBackToItsParameterSet) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(ABS_SOURCE_DIR) / "hil" / "scenarios")) {
    if (e.path().extension() != ".toml" || e.path().parent_path().filename() == "bad") continue;
    const abs_hil::Scenario sc = abs_hil::load_scenario(e.path().string());
    for (const std::string alg : {sc.controller.algorithm, std::string("pid"), std::string("qlf")}) {
      const BcuConfig c = abs_hil::bcu_config_from_scenario(sc, alg);
      const std::string path = write_temp("resolved.toml", abs_hil::bcu_config_text(c, "test"));
      const BcuConfig back = abs_hil::load_bcu_config(path);
      EXPECT_TRUE(same_params(abs_hil::bcu_firmware_params(back), abs_hil::bcu_params_from_scenario(sc, alg)))
          << e.path() << " " << alg;
      EXPECT_EQ(back.restart_at_s, c.restart_at_s) << e.path();
      EXPECT_EQ(back.period_s, sc.simulation.bcu_period_s) << e.path();
    }
    ++n;
  }
  EXPECT_GT(n, 50);
}

TEST(BcuConfig, WithoutADeclaredRunwayTheBcuKeepsItsFilesNotTheRunways) {
  const std::string icy_runway = "[[runway]]\nmodel = \"burckhardt\"\nc1 = 0.05\nc2 = 306.39\nc3 = 0.0\n";
  abs_hil::Scenario sc = abs_hil::load_scenario(write_temp("icy_undeclared.toml", icy_runway));
  EXPECT_EQ(abs_hil::bcu_params_from_scenario(sc, "nsmcr").model.tyre.c1, abs_tyre_dry_asphalt().c1);
  sc.controller.declared_runway = "icy";
  EXPECT_EQ(abs_hil::bcu_params_from_scenario(sc, "nsmcr").model.tyre.c1, abs_tyre_ice().c1);
  // a parameter file for a BCU set up for wet
  write_temp("wet_bcu.toml", "declared_runway = \"wet\"\nlambda_d = 0.10\nlambda_p = 0.13\n");
  sc = abs_hil::load_scenario(write_temp("icy_wet_bcu.toml", icy_runway + "[controller]\nparameters = \"wet_bcu.toml\"\n"));
  const abs_bcu_params_t p = abs_hil::bcu_params_from_scenario(sc, sc.controller.algorithm);
  EXPECT_EQ(p.model.tyre.c1, abs_tyre_wet_asphalt().c1);
  EXPECT_FLOAT_EQ(p.lambda_d, 0.10f);
}

TEST(BcuConfig, TheScenarioOverridesItsFile) {
  write_temp("blf_bcu.toml", "algorithm = \"blf\"\n[gains]\nc1 = 40.0\nr1 = 5.0\n[model]\nkb = 2.0e-3\n");
  abs_hil::Scenario sc = abs_hil::load_scenario(
      write_temp("blf_scenario.toml", "[controller]\nparameters = \"blf_bcu.toml\"\nc1 = 60.0\n"));
  EXPECT_EQ(sc.controller.algorithm, "blf");
  const abs_bcu_params_t p = abs_hil::bcu_params_from_scenario(sc, sc.controller.algorithm);
  EXPECT_EQ(p.algorithm, ABS_ALG_BLF);
  EXPECT_FLOAT_EQ(p.blf.c1, 60.0f) << "the scenario's gain over the file's";
  EXPECT_FLOAT_EQ(p.blf.r1, 5.0f) << "the file's gain where the scenario is silent";
  EXPECT_FLOAT_EQ(p.model.kb, 2.0e-3f) << "the file's brake gain, not the aircraft's";
  // the aircraft tells the BCU its weight and balance; the wheel and brake only with a stated error
  sc.aircraft.mass = 11000.0;
  sc.aircraft.hc = 1.6;
  sc.aircraft.wheel_radius = 0.40;
  abs_bcu_params_t q = abs_hil::bcu_params_from_scenario(sc, "blf");
  EXPECT_FLOAT_EQ(q.model.mass_kg, 11000.0f);
  EXPECT_FLOAT_EQ(q.model.hc_m, 1.6f);
  EXPECT_FLOAT_EQ(q.model.wheel_radius_m, 0.35f) << "a BCU is flashed with its wheel, not told the plant's";
  sc.controller.wheel_radius_error = 0.05;
  sc.controller.mass_error = -0.1;
  q = abs_hil::bcu_params_from_scenario(sc, "blf");
  EXPECT_FLOAT_EQ(q.model.wheel_radius_m, 0.42f);
  EXPECT_FLOAT_EQ(q.model.mass_kg, 9900.0f);
}

TEST(BcuConfig, AProcessTakesTheFileWithItsCommandLine) {
  const std::string path =
      write_temp("process.toml", "algorithm = \"pid\"\nperiod_s = 0.002\n[test_hooks]\nrestart_at_s = [1.0, 2.5]\n");
  const abs_hil::BcuProcessSetup s = abs_hil::bcu_process_setup(path, "nsmcr", {{"handover_speed_mps", 9.0}});
  EXPECT_EQ(s.params.algorithm, ABS_ALG_NSMCR);
  EXPECT_FLOAT_EQ(s.params.handover_speed_mps, 9.0f);
  EXPECT_EQ(s.config.period_s, 0.002);
  ASSERT_EQ(s.restarts.size(), 2u);
  EXPECT_EQ(s.restarts[1].start_s, 2.5);
  EXPECT_FALSE(s.restarts[1].hang);
  EXPECT_EQ(refusal([&] { abs_hil::bcu_process_setup(path, "", {{"c1", -5.0}}); }), "--set c1");
  EXPECT_EQ(refusal([&] { abs_hil::bcu_process_setup(path, "fuzzy", {}); }), "");
  std::string msg;
  refusal([&] { abs_hil::bcu_process_setup(path, "fuzzy", {}); }, &msg);
  EXPECT_NE(msg.find("unknown algorithm 'fuzzy'"), std::string::npos) << msg;
}

struct BadFile {
  const char* text;
  const char* key;
  const char* says;
};

TEST(BcuConfig, ABadFileIsRefusedNamingItsKey) {
  const std::vector<BadFile> cases = {
      {"algorithm = \"fast\"\n", "algorithm", "not one of"},
      {"n_wheels = 5\n", "n_wheels", "[1, 4]"},
      {"period_s = 0.0\n", "period_s", "out of range"},
      {"declared_runway = \"sand\"\n", "declared_runway", "not one of: dry wet icy"},
      {"lambda_d = 0.2\nlambda_p = 0.1\n", "lambda_p", "greater than lambda_d"},
      {"lambda_d = \"auto\"\nlambda_p = 0.1\n", "lambda_p", "must not be given"},
      {"lambda_d = \"peak\"\n", "lambda_d", "\"auto\""},
      {"[model]\nmass_kg = -1.0\n", "model.mass_kg", "out of range"},
      {"[model]\nmass = 12000.0\n", "model.mass", "unknown model key"},
      {"[limits]\np_max_pa = \"high\"\n", "limits.p_max_pa", "expected a number"},
      {"[gains]\nc1 = -1.0\n", "gains.c1", "must be in"},
      {"[gains]\nc9 = 1.0\n", "gains.c9", "unknown gain"},
      {"[test_hooks]\nrestart_at_s = 1.0\n", "test_hooks.restart_at_s", "expected an array"},
      {"[test_hooks]\nrestart_at_s = [-1.0]\n", "test_hooks.restart_at_s", "element 0"},
      {"speed = 3\n", "speed", "unknown key"},
      {"algorithm = \n", "", "invalid TOML at line 1"},
  };
  for (const BadFile& c : cases) {
    const std::string path = write_temp("bad.toml", c.text);
    std::string msg;
    EXPECT_EQ(refusal([&] { abs_hil::load_bcu_config(path); }, &msg), c.key) << c.text;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
  }
}

TEST(BcuConfig, AScenarioWhoseBcuCannotBeConfiguredIsRefused) {
  std::string msg;
  EXPECT_EQ(refusal([&] { abs_hil::load_scenario(write_temp("s1.toml", "[controller]\nparameters = \"nowhere.toml\"\n")); },
                    &msg),
            "controller.parameters");
  EXPECT_NE(msg.find("nowhere.toml"), std::string::npos) << msg;
  const abs_hil::Scenario four = abs_hil::load_scenario(write_temp("s2.toml", "[aircraft]\nn_wheels = 4\n"));
  EXPECT_EQ(refusal([&] { abs_hil::bcu_params_from_scenario(four, "nsmcr"); }, &msg), "controller.parameters");
  EXPECT_NE(msg.find("configured for 2 wheels, the aircraft has 4"), std::string::npos) << msg;
  const abs_hil::Scenario told =
      abs_hil::load_scenario(write_temp("s3.toml", "[aircraft]\nn_wheels = 4\n[controller]\nn_wheels = 4\n"));
  EXPECT_EQ(abs_hil::bcu_params_from_scenario(told, "nsmcr").n_wheels, 4u);
  EXPECT_EQ(refusal([&] { abs_hil::bcu_params_from_scenario(abs_hil::reference_scenario(), "fast"); }),
            "controller.algorithm");
  // a file whose lambda is "auto" and a scenario that fixes it
  write_temp("auto_bcu.toml", "lambda_d = \"auto\"\n");
  const abs_hil::Scenario fixed = abs_hil::load_scenario(
      write_temp("s4.toml", "[controller]\nparameters = \"auto_bcu.toml\"\nlambda_d = 0.1\nlambda_p = 0.15\n"));
  EXPECT_FALSE(abs_hil::bcu_params_from_scenario(fixed, "nsmcr").lambda_auto);
  EXPECT_EQ(refusal([&] {
              abs_hil::load_scenario(
                  write_temp("s5.toml", "[controller]\nparameters = \"auto_bcu.toml\"\nlambda_p = 0.15\n"));
            }),
            "controller.lambda_p");
}

}  // namespace
