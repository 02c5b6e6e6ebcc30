// lambda_d = "auto": the BCU finds the peak itself (issue 8 targets).
#include <gtest/gtest.h>
#include <cmath>
#include <string>

#include "abs_hil/closed_loop.hpp"

namespace {
const std::string kDir = ABS_SCENARIO_DIR;

abs_hil::RunRecord run(const std::string& file) {
  abs_hil::RunOptions o;
  return abs_hil::run_in_process(abs_hil::load_scenario(kDir + "/" + file), o);
}

class TableOne : public ::testing::TestWithParam<std::string> {};
class Switching : public ::testing::TestWithParam<std::string> {};
}  // namespace

TEST_P(TableOne, AutoStopsWithinOnePercentOfTheCorrectFixedReference) {
  const auto fixed = run(GetParam() + ".toml");
  const auto autom = run("auto/" + GetParam() + ".toml");
  EXPECT_EQ(autom.lambda_mode, "auto");
  EXPECT_TRUE(autom.stopped);
  EXPECT_LT(std::fabs(autom.distance_m - fixed.distance_m) / fixed.distance_m, 0.01)
      << "auto " << autom.distance_m << " m, fixed " << fixed.distance_m << " m";
  EXPECT_LE(autom.oracle_ratio, 1.03);
  EXPECT_EQ(autom.locked_wheel_s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Runways, TableOne, ::testing::Values("dry", "wet", "icy"));

TEST_P(Switching, AutoHandlesASurfaceChangeMidStop) {
  const auto r = run("auto/" + GetParam() + ".toml");
  EXPECT_TRUE(r.stopped);
  EXPECT_LE(r.oracle_ratio, 1.05);
  EXPECT_EQ(r.locked_wheel_s, 0.0);
  // slip no more than 0.03 above the current surface's peak slip for longer than 0.2 s
  EXPECT_LE(r.max_time_over_peak_s, 0.2);
}

INSTANTIATE_TEST_SUITE_P(Runways, Switching,
                         ::testing::Values("dry_to_wet", "wet_to_ice", "ice_to_dry", "mixed"));

TEST(AutoScenario, LambdaPWithAutoIsRefusedByName) {
  // a scenario cannot give lambda_p when the BCU derives it
  try {
    abs_hil::load_scenario(kDir + "/bad/auto_with_lambda_p.toml");
    FAIL() << "accepted lambda_p with lambda_d = \"auto\"";
  } catch (const abs_hil::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.lambda_p"), std::string::npos) << e.what();
  }
}
