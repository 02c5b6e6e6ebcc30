// Scenario loader: shipped scenarios load, reference file equals the compiled
// defaults, every deliberately broken file is refused naming file and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "abs_hil/scenario.hpp"

using namespace abs_plant;
using namespace abs_hil;  // the scenario loader (hil/include/abs_hil/scenario.hpp)

namespace {
const std::string kDir = ABS_SCENARIO_DIR;

std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "abs_plant_test_scenario";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST(plant_scenario, ShippedScenariosLoad) {
  struct Case {
    const char* file;
    double c1, c2, c3, ld, lp;
  };
  for (const Case& c : {Case{"dry", 1.2801, 23.99, 0.52, 0.12, 0.17}, Case{"wet", 0.857, 33.822, 0.347, 0.10, 0.13},
                        Case{"icy", 0.05, 306.39, 0.0, 0.05, 0.08}}) {
    SCOPED_TRACE(c.file);
    const Scenario sc = load_scenario(kDir + "/" + c.file + ".toml");
    EXPECT_EQ(sc.controller.algorithm, "nsmcr");
    EXPECT_DOUBLE_EQ(sc.v0, 80.0);
    EXPECT_DOUBLE_EQ(sc.t_max, 300.0);
    ASSERT_EQ(sc.runway.size(), 1u);
    EXPECT_EQ(sc.runway[0].tyre.kind, TyreKind::burckhardt);
    EXPECT_DOUBLE_EQ(sc.runway[0].tyre.c1, c.c1);
    EXPECT_DOUBLE_EQ(sc.runway[0].tyre.c2, c.c2);
    EXPECT_DOUBLE_EQ(sc.runway[0].tyre.c3, c.c3);
    EXPECT_DOUBLE_EQ(sc.controller.lambda_d, c.ld);
    EXPECT_DOUBLE_EQ(sc.controller.lambda_p, c.lp);
    EXPECT_EQ(sc.source_path, kDir + "/" + c.file + ".toml");
  }
}

TEST(plant_scenario, ReferenceFileEqualsCompiledDefaults) {
  const std::string path = write_temp("empty.toml", "# nothing: every key defaults\n");
  const Scenario sc = load_scenario(path);
  const AircraftParams ref;
  const AircraftParams& p = sc.aircraft;
  EXPECT_EQ(sc.aircraft_file, reference_aircraft_path());
  EXPECT_DOUBLE_EQ(p.mass, ref.mass);
  EXPECT_DOUBLE_EQ(p.g, ref.g);
  EXPECT_DOUBLE_EQ(p.rho, ref.rho);
  EXPECT_DOUBLE_EQ(p.cy, ref.cy);
  EXPECT_DOUBLE_EQ(p.sy, ref.sy);
  EXPECT_DOUBLE_EQ(p.cx, ref.cx);
  EXPECT_DOUBLE_EQ(p.sx, ref.sx);
  EXPECT_DOUBLE_EQ(p.ti, ref.ti);
  EXPECT_DOUBLE_EQ(p.kt, ref.kt);
  EXPECT_DOUBLE_EQ(p.mu_r, ref.mu_r);
  EXPECT_DOUBLE_EQ(p.a, ref.a);
  EXPECT_DOUBLE_EQ(p.b, ref.b);
  EXPECT_DOUBLE_EQ(p.hc, ref.hc);
  EXPECT_DOUBLE_EQ(p.ht, ref.ht);
  EXPECT_EQ(p.n_wheels, ref.n_wheels);
  EXPECT_DOUBLE_EQ(p.wheel_radius, ref.wheel_radius);
  EXPECT_DOUBLE_EQ(p.wheel_inertia, ref.wheel_inertia);
  EXPECT_DOUBLE_EQ(p.wheel_damping, ref.wheel_damping);
  EXPECT_DOUBLE_EQ(p.kb, ref.kb);
  EXPECT_DOUBLE_EQ(p.cb, ref.cb);
  EXPECT_DOUBLE_EQ(p.l0, ref.l0);
  EXPECT_DOUBLE_EQ(p.w_max, ref.w_max);
  EXPECT_DOUBLE_EQ(p.p_max, ref.p_max);
  EXPECT_DOUBLE_EQ(p.tau_m, ref.tau_m);
  EXPECT_DOUBLE_EQ(p.stop_speed, 0.5);
  EXPECT_DOUBLE_EQ(p.x_max, 2.0e-3);  // p_max / cb
  // Other defaults.
  EXPECT_EQ(sc.name, "empty");
  EXPECT_DOUBLE_EQ(sc.v0, 80.0);
  EXPECT_DOUBLE_EQ(sc.t_max, 300.0);
  ASSERT_EQ(sc.runway.size(), 1u);
  EXPECT_NEAR(sc.runway[0].tyre.peak().mu_peak, 1.170, 5e-4);  // dry asphalt
  EXPECT_EQ(sc.controller.algorithm, "nsmcr");
  EXPECT_DOUBLE_EQ(sc.simulation.bcu_period_s, 0.001);
  EXPECT_EQ(sc.simulation.substeps, 4);
  EXPECT_DOUBLE_EQ(sc.pilot.demand_pa, 10.0e6);
  EXPECT_DOUBLE_EQ(sc.pilot.apply_time_s, 0.0);
  EXPECT_EQ(sc.sensors.seed, 1u);
  EXPECT_EQ(sc.sensors.wheel_speed.delay_periods, 0);
}

TEST(plant_scenario, OverridesAndFullSchema) {
  const std::string path = write_temp("full.toml", R"(
[scenario]
name = "mixed"
v0 = 70
t_max = 120.0
[aircraft]
mass = 10000.0
n_wheels = 4
p_max = 8.0e6
[[runway]]
from = 0.0
model = "burckhardt"
name = "dry"
[[runway]]
from = 300.0
model = "pacejka"
B = 12.0
C = 1.8
D = 0.9
E = 0.5
[[runway]]
from = 600
model = "paper_literal"
D = 1.2801
B = 23.99
C = 0.52
[controller]
algorithm = "pid"
lambda_d = 0.1
lambda_p = 0.15
kp = 2.0
etm_theta = 0.05
handover_speed_mps = 5
[sensors]
seed = 42
wheel_speed = { noise_std = 0.1, quant_step = 0.05, delay_periods = 2 }
[sensors.pressure]
dropout = 0.01
[simulation]
bcu_period_s = 0.002
substeps = 8
[pilot]
demand_pa = 6.0e6
apply_time_s = 0.5
)");
  const Scenario sc = load_scenario(path);
  EXPECT_EQ(sc.name, "mixed");
  EXPECT_DOUBLE_EQ(sc.v0, 70.0);
  EXPECT_DOUBLE_EQ(sc.aircraft.mass, 10000.0);
  EXPECT_EQ(sc.aircraft.n_wheels, 4);
  EXPECT_DOUBLE_EQ(sc.aircraft.x_max, 8.0e6 / 5.0e9);
  EXPECT_DOUBLE_EQ(sc.aircraft.wheel_radius, 0.35);  // untouched default
  ASSERT_EQ(sc.runway.size(), 3u);
  EXPECT_EQ(sc.runway[1].tyre.kind, TyreKind::pacejka);
  EXPECT_DOUBLE_EQ(sc.runway[1].tyre.E, 0.5);
  EXPECT_EQ(sc.runway[2].tyre.kind, TyreKind::paper_literal);
  EXPECT_DOUBLE_EQ(sc.runway[2].from_m, 600.0);
  EXPECT_EQ(&segment_at(sc, 299.9), &sc.runway[0]);
  EXPECT_EQ(&segment_at(sc, 300.0), &sc.runway[1]);
  EXPECT_EQ(&segment_at(sc, 1e5), &sc.runway[2]);
  EXPECT_EQ(sc.controller.algorithm, "pid");
  EXPECT_EQ(sc.controller.numbers.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.controller.numbers.at("kp"), 2.0);
  EXPECT_DOUBLE_EQ(sc.controller.numbers.at("handover_speed_mps"), 5.0);
  EXPECT_EQ(sc.sensors.seed, 42u);
  EXPECT_EQ(sc.sensors.wheel_speed.delay_periods, 2);
  EXPECT_DOUBLE_EQ(sc.sensors.wheel_speed.quant_step, 0.05);
  EXPECT_DOUBLE_EQ(sc.sensors.pressure.dropout, 0.01);
  EXPECT_DOUBLE_EQ(sc.simulation.bcu_period_s, 0.002);
  EXPECT_EQ(sc.simulation.substeps, 8);
  EXPECT_DOUBLE_EQ(sc.pilot.demand_pa, 6.0e6);
  EXPECT_DOUBLE_EQ(sc.pilot.apply_time_s, 0.5);
}

TEST(plant_scenario, EveryControllerNumberKeyIsAccepted) {
  std::string text = "[controller]\n";
  for (const auto& k : controller_number_keys()) text += k + " = -1.5\n";
  const Scenario sc = load_scenario(write_temp("numbers.toml", text));
  EXPECT_EQ(sc.controller.numbers.size(), controller_number_keys().size());
  EXPECT_EQ(controller_number_keys().size(), 27u);
}

TEST(plant_scenario, AircraftFileRelativeToScenario) {
  const auto dir = std::filesystem::temp_directory_path() / "abs_plant_test_scenario" / "sub";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "light.toml") << "[aircraft]\nmass = 8000.0\nwheel_radius = 0.3\n";
  std::ofstream(dir / "s.toml") << "[scenario]\naircraft_file = \"light.toml\"\n[aircraft]\nwheel_radius = 0.32\n";
  const Scenario sc = load_scenario((dir / "s.toml").string());
  EXPECT_DOUBLE_EQ(sc.aircraft.mass, 8000.0);          // from the aircraft file
  EXPECT_DOUBLE_EQ(sc.aircraft.wheel_radius, 0.32);    // scenario override wins
  EXPECT_DOUBLE_EQ(sc.aircraft.wheel_inertia, 3.0);    // compiled default
}

struct BadCase {
  const char* file;
  const char* key;       // dotted key the message must name ("" for none)
  const char* fragment;  // part of the allowed range or type
};

class plant_bad_scenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(plant_bad_scenario, IsRefusedNamingFileAndKey) {
  const BadCase& c = GetParam();
  const std::string path = kDir + "/bad/" + c.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    (void)load_scenario(path);
    FAIL() << path << " was accepted";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "more than one line: " << msg;
    EXPECT_NE(msg.find(c.file), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
    EXPECT_EQ(e.key(), c.key) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, plant_bad_scenario,
    ::testing::Values(BadCase{"unknown_key.toml", "aircraft.masss", "allowed: mass"},
                      BadCase{"unknown_table.toml", "engine", "allowed: scenario"},
                      BadCase{"wrong_type.toml", "scenario.v0", "expected a number in (0, 200], got a string"},
                      BadCase{"out_of_range.toml", "controller.lambda_d", "allowed (0, 1)"},
                      BadCase{"n_wheels_range.toml", "aircraft.n_wheels", "[1, 4]"},
                      BadCase{"invalid_toml.toml", "", "invalid TOML at line 3"},
                      BadCase{"runway_not_zero.toml", "runway[0].from", "start at 0 m"},
                      BadCase{"runway_not_increasing.toml", "runway[2].from", "increasing"},
                      BadCase{"lambda_order.toml", "controller.lambda_p", "greater than controller.lambda_d"},
                      BadCase{"paper_literal_ice.toml", "runway[0].C", "C = 0"},
                      BadCase{"bad_algorithm.toml", "controller.algorithm", "pid qlf blf bsmc nsmc nsmcf nsmcr"},
                      BadCase{"wrong_model_key.toml", "runway[0].c1", "pacejka"},
                      BadCase{"bad_controller_number.toml", "controller.eps1", "got a string"},
                      BadCase{"missing_aircraft_file.toml", "scenario.aircraft_file", "no_such_aircraft.toml"},
                      // [pilot] profile, one file per rule
                      BadCase{"pilot_profile_with_demand.toml", "pilot.profile", "not allowed together with pilot.demand_pa"},
                      BadCase{"pilot_profile_with_apply_time.toml", "pilot.profile",
                              "not allowed together with pilot.apply_time_s"},
                      BadCase{"pilot_profile_empty.toml", "pilot.profile", "at least one [t_s, demand_pa] point"},
                      BadCase{"pilot_profile_not_increasing.toml", "pilot.profile[2]",
                              "strictly increase: t_s 2 s is not greater than 2 s"},
                      BadCase{"pilot_profile_negative_time.toml", "pilot.profile[0]", "t_s -0.5 s out of range, allowed [0, 86400]"},
                      BadCase{"pilot_profile_over_pmax.toml", "pilot.profile[1]",
                              "demand_pa 12000000 Pa out of range, allowed [0, 10000000]"},
                      BadCase{"pilot_profile_negative_demand.toml", "pilot.profile[0]",
                              "demand_pa -100000 Pa out of range, allowed [0, 10000000]"},
                      BadCase{"pilot_profile_bad_point.toml", "pilot.profile[0]", "two numbers, got an array of 3"},
                      BadCase{"pilot_profile_not_number.toml", "pilot.profile[0]", "demand_pa: expected a number, got a string"},
                      BadCase{"pilot_profile_wrong_type.toml", "pilot.profile", "expected an array of [t_s, demand_pa] points, got a string"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(plant_scenario, MissingFileIsRefused) {
  try {
    (void)load_scenario("/nonexistent/dir/none.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/none.toml: cannot open file"), std::string::npos)
        << e.what();
  }
}

TEST(plant_scenario, IntegerWhereFloatIsFineButNotTheReverse) {
  EXPECT_NO_THROW(load_scenario(write_temp("int.toml", "[aircraft]\nmass = 12000\n")));
  try {
    (void)load_scenario(write_temp("float_wheels.toml", "[aircraft]\nn_wheels = 2.0\n"));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "aircraft.n_wheels");
    EXPECT_NE(std::string(e.what()).find("expected an integer"), std::string::npos) << e.what();
  }
}

TEST(plant_scenario, DerivedStrokeCannotBeSet) {
  EXPECT_THROW(load_scenario(write_temp("xmax.toml", "[aircraft]\nx_max = 0.01\n")), ScenarioError);
}

TEST(plant_scenario, PilotDemandAboveMaxPressureIsRefused) {
  try {
    (void)load_scenario(write_temp("pilot.toml", "[pilot]\ndemand_pa = 2.0e7\n"));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "pilot.demand_pa");
    EXPECT_NE(std::string(e.what()).find("[0, 10000000]"), std::string::npos) << e.what();
  }
}


TEST(plant_scenario, PilotProfileIsReadInOrder) {
  const Scenario sc = load_scenario(
      write_temp("profile.toml", "[pilot]\nprofile = [[0, 3.0e6], [2.0, 3.0e6], [2.01, 1e7], [5, 0]]\n"));
  ASSERT_EQ(sc.pilot.profile.size(), 4u);
  EXPECT_DOUBLE_EQ(sc.pilot.profile[0].t_s, 0.0);  // an integer literal is a number
  EXPECT_DOUBLE_EQ(sc.pilot.profile[0].demand_pa, 3.0e6);
  EXPECT_DOUBLE_EQ(sc.pilot.profile[2].t_s, 2.01);
  EXPECT_DOUBLE_EQ(sc.pilot.profile[2].demand_pa, 1.0e7);
  EXPECT_DOUBLE_EQ(sc.pilot.profile[3].t_s, 5.0);
  EXPECT_DOUBLE_EQ(sc.pilot.profile[3].demand_pa, 0.0);
  // a demand of exactly p_max is allowed; the bound follows aircraft.p_max
  EXPECT_NO_THROW(load_scenario(write_temp("profile_pmax.toml", "[pilot]\nprofile = [[0.0, 10.0e6]]\n")));
  EXPECT_NO_THROW(load_scenario(
      write_temp("profile_pmax12.toml", "[aircraft]\np_max = 12.0e6\n[pilot]\nprofile = [[0.0, 12.0e6]]\n")));
  EXPECT_THROW(load_scenario(write_temp("profile_pmax8.toml",
                                        "[aircraft]\np_max = 8.0e6\n[pilot]\nprofile = [[0.0, 9.0e6]]\n")),
               ScenarioError);
}

TEST(plant_scenario, PilotDemandFollowsTheProfile) {
  PilotConfig p;
  p.profile = {{1.0, 2.0e6}, {2.0, 6.0e6}, {3.0, 0.0}};
  EXPECT_DOUBLE_EQ(pilot_demand(p, 0.0), 0.0);        // zero before the first point
  EXPECT_DOUBLE_EQ(pilot_demand(p, 0.999), 0.0);
  EXPECT_DOUBLE_EQ(pilot_demand(p, 1.0), 2.0e6);      // on a point
  EXPECT_DOUBLE_EQ(pilot_demand(p, 1.25), 3.0e6);     // linear between points
  EXPECT_DOUBLE_EQ(pilot_demand(p, 2.0), 6.0e6);
  EXPECT_DOUBLE_EQ(pilot_demand(p, 2.75), 1.5e6);
  EXPECT_DOUBLE_EQ(pilot_demand(p, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(pilot_demand(p, 100.0), 0.0);      // held after the last point
  p.profile = {{0.0, 4.0e6}};
  EXPECT_DOUBLE_EQ(pilot_demand(p, 0.0), 4.0e6);
  EXPECT_DOUBLE_EQ(pilot_demand(p, 50.0), 4.0e6);
  // without a profile: demand_pa from apply_time_s on, zero before
  PilotConfig q;
  q.demand_pa = 7.0e6;
  q.apply_time_s = 0.5;
  EXPECT_DOUBLE_EQ(pilot_demand(q, 0.499), 0.0);
  EXPECT_DOUBLE_EQ(pilot_demand(q, 0.5), 7.0e6);
  EXPECT_DOUBLE_EQ(pilot_demand(q, 9.0), 7.0e6);
}
