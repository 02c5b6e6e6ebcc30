// The residuals' calibration (docs/safety.md section 2, issue 25): over every
// scenario of hil/scenarios whose faults do not touch the signal a residual
// judges, its smoothed innovation stays well inside its allowance. This is
// the command behind the calibration figures of docs/safety.md:
//   ctest --test-dir build/host -R ResidualCalibration -V
// (each scenario's peaks are printed). The ground observer's innovation is
// judged against its smallest allowance, obs_decel_abs_mps2 x obs_tau_s (the
// allowance grows with the deceleration), so the ratio printed is an upper
// bound of the one the firmware compares. The brakes' balance against the
// aircraft's deceleration (brakes_reach_ground) judges the wheel speeds, the
// ground speed and the pressures at once: its CUSUM is calibrated on the
// scenarios without a fault on any of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "abs_hil/closed_loop.hpp"
#include "abs_hil/scenario.hpp"

namespace {

const std::string kDir = ABS_SCENARIO_DIR;

// the fault touches what the ground observer or the screw model judges
bool touches_ground(const abs_hil::FaultConfig& f) {
  return f.kind.rfind("sensor_", 0) == 0 && f.signal == "ground_speed";
}
bool touches_wheel(const abs_hil::FaultConfig& f) {
  return f.kind.rfind("sensor_", 0) == 0 && f.signal == "wheel_speed";
}
// every wheel's reading wrong at once (the RDU's wheel data): the brakes' torque
// no longer reaches the ground under the wheels the slip loops lock, which the
// observer sees as a ground speed that runs ahead (obs_alarm then judges which)
bool touches_every_wheel(const abs_hil::FaultConfig& f) { return touches_wheel(f) && f.wheel < 0; }
bool touches_pressure(const abs_hil::FaultConfig& f) {
  return (f.kind.rfind("sensor_", 0) == 0 &&
          (f.signal == "pressure" || f.signal == "emac_saturated" || f.signal == "emac_fault")) ||
         f.kind == "actuator_stuck" || f.kind == "emac_saturation";
}

}  // namespace

TEST(ResidualCalibration, TheInnovationsStayWellInsideTheirAllowancesWithoutTheirFaults) {
  std::vector<std::string> files;
  for (const char* sub : {"", "auto", "faults", "hazards", "pilot", "surprise", "degraded"})
    for (const auto& e : std::filesystem::directory_iterator(kDir + "/" + sub))
      if (e.path().extension() == ".toml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 50u);
  double obs_worst = 0.0, screw_worst = 0.0, cusum_worst = 0.0, bg_worst = 0.0;
  int judged_obs = 0, judged_screw = 0, judged_bg = 0;
  for (const std::string& path : files) {
    const abs_hil::Scenario sc = abs_hil::load_scenario(path);
    bool ground = false, pressure = false, wheel = false;
    for (const auto& f : sc.faults) {
      ground = ground || touches_ground(f) || touches_every_wheel(f);
      pressure = pressure || touches_pressure(f);
      wheel = wheel || touches_wheel(f);
    }
    if (ground && pressure) continue;
    double obs_peak = 0.0, screw_peak = 0.0, cusum_peak = 0.0, obs_min_allow = 0.0, bg_peak = 0.0;
    bool condemned = false;
    abs_hil::RunOptions opt;
    opt.on_period = [&](const abs_hil::PeriodView& v) {
      const abs_prot_params_t& pp = v.bcu.p.prot;
      obs_min_allow = pp.obs_decel_abs_mps2 * pp.obs_tau_s;
      if (v.bcu.prot.obs_on) obs_peak = std::max(obs_peak, std::fabs(double(v.bcu.prot.obs_e_mps)));
      bg_peak = std::max(bg_peak, double(v.bcu.prot.bg_cusum_mps));
      for (uint16_t w = 0; w < v.bcu.p.n_wheels; ++w) condemned = condemned || v.bcu.prot.wheel_bad[w];
      for (uint16_t w = 0; w < v.bcu.p.n_wheels; ++w)
        if (v.bcu.ch[w].scr_on) {
          screw_peak = std::max(screw_peak, std::fabs(double(v.bcu.ch[w].scr_e_pa)));
          cusum_peak = std::max({cusum_peak, double(v.bcu.ch[w].scr_cu_hi), double(v.bcu.ch[w].scr_cu_lo)});
        }
    };
    (void)abs_hil::run_in_process(sc, opt);
    const std::string name = std::filesystem::relative(path, kDir).string();
    if (!ground && obs_min_allow > 0.0) {
      const double r = obs_peak / obs_min_allow;
      std::printf("%-40s observer %.3f m/s = %.2f of its smallest allowance\n", name.c_str(), obs_peak, r);
      EXPECT_LE(r, 0.8) << name;
      obs_worst = std::max(obs_worst, r);
      ++judged_obs;
    }
    if (!ground && !pressure && !wheel) {
      std::printf("%-40s the brakes' balance %.4f m/s = %.2f of its threshold\n", name.c_str(), bg_peak,
                  bg_peak / 0.05);
      EXPECT_FALSE(condemned) << name << ": a wheel speed condemned without a sensor fault";
      if (sc.faults.empty()) EXPECT_LE(bg_peak, 0.5 * 0.05) << name << ": half of ABS_BG_THRESHOLD_MPS";
      bg_worst = std::max(bg_worst, bg_peak);
      ++judged_bg;
    }
    if (!pressure) {
      std::printf("%-40s screw model %.4f MPa, its CUSUM %.2f kPa s\n", name.c_str(), screw_peak / 1e6,
                  cusum_peak / 1e3);
      EXPECT_LE(screw_peak, 0.5 * 0.15e6) << name << ": half of ABS_SCREW_ALLOW_PA";
      EXPECT_LE(cusum_peak, 0.5 * 0.05 * 0.15e6) << name << ": half of ABS_SCREW_CUSUM_PA_S";
      screw_worst = std::max(screw_worst, screw_peak);
      cusum_worst = std::max(cusum_worst, cusum_peak);
      ++judged_screw;
    }
  }
  std::printf(
      "worst: the brakes' balance %.4f m/s over %d scenarios\n", bg_worst, judged_bg);
  EXPECT_GT(judged_bg, 40);
  std::printf(
      "worst: observer %.2f of its smallest allowance over %d scenarios, screw model %.4f MPa (its CUSUM %.2f kPa s) "
      "over %d\n",
      obs_worst, judged_obs, screw_worst / 1e6, cusum_worst / 1e3, judged_screw);
  EXPECT_GT(judged_obs, 40);
  EXPECT_GT(judged_screw, 40);
}
