// The closed-loop driver (abs_hil::run_closed_loop) behind its link interface:
// any link sees the same periods, restarts and failures; a link that only
// forwards to InProcessLink reproduces run_in_process exactly.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "abs_hil/closed_loop.hpp"

namespace {

const std::string kDir = ABS_SCENARIO_DIR;

// Forwards to the in-process firmware and records what the driver asks.
class RecordingLink : public abs_hil::BcuLink {
 public:
  RecordingLink(const abs_hil::Scenario& sc, const abs_hil::RunOptions& opt, uint64_t fail_at = UINT64_MAX)
      : inner_(sc, abs_hil::bcu_params_from_scenario(sc, sc.controller.algorithm), opt), fail_at_(fail_at) {}
  void restart_bcu() override {
    restarts.push_back(next_k);
    inner_.restart_bcu();
  }
  bool exchange(uint64_t k, const abs_plant::PlantState& st, const std::vector<abs_can_frame_t>& to_bcu,
                std::vector<abs_can_frame_t>& from_bcu) override {
    EXPECT_EQ(k, next_k) << "periods out of order";
    EXPECT_TRUE(from_bcu.empty()) << "the driver hands over an empty answer";
    if (k == fail_at_) return false;
    ++exchanges;
    frames_to_bcu += to_bcu.size();
    return inner_.exchange(k, st, to_bcu, from_bcu);
  }
  void period_done(const abs_hil::PeriodDone& d) override {
    EXPECT_EQ(d.k, next_k);
    ++next_k;
    inner_.period_done(d);
  }
  std::string failure() const override { return "link failed at period " + std::to_string(fail_at_); }

  uint64_t next_k = 0, exchanges = 0, frames_to_bcu = 0;
  std::vector<uint64_t> restarts;  // the period each restart preceded

 private:
  abs_hil::InProcessLink inner_;
  uint64_t fail_at_;
};

TEST(LoopDriver, AForwardingLinkReproducesRunInProcess) {
  const abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/faults/bcu_restart.toml");
  abs_hil::RunOptions opt;
  const abs_hil::RunRecord ref = abs_hil::run_in_process(sc, opt);
  RecordingLink link(sc, opt);
  const abs_hil::LoopResult res = abs_hil::run_closed_loop(sc, sc.controller.algorithm, link, false);
  ASSERT_TRUE(res.completed);
  EXPECT_EQ(abs_hil::to_json(res.record), abs_hil::to_json(ref));
  EXPECT_TRUE(res.record.stopped);
  EXPECT_EQ(link.exchanges, res.periods);
  EXPECT_EQ(res.record.periods, res.periods);
  EXPECT_GT(link.frames_to_bcu, 3 * res.periods) << "RDU, EMAC feedback and demand frames every period";
  // the scenario restarts the BCU once, 1 s into the stop: before period 1000
  ASSERT_EQ(link.restarts.size(), 1u);
  EXPECT_EQ(link.restarts[0], 1000u);
}

TEST(LoopDriver, ReferencesGivenBeforehandAreTheRecordsAndNothingElseChanges) {
  // abs-plant computes the oracle and the actuator bound before it goes real time and hands them in
  const abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/dry.toml");
  abs_hil::RunOptions opt;
  RecordingLink own(sc, opt);
  const abs_hil::LoopResult a = abs_hil::run_closed_loop(sc, sc.controller.algorithm, own, false);
  ASSERT_TRUE(a.completed);
  EXPECT_GT(a.record.oracle_distance_m, 400.0);
  EXPECT_GE(a.record.actuator_bound_distance_m, a.record.oracle_distance_m);
  RecordingLink given(sc, opt);
  const abs_hil::LoopResult b = abs_hil::run_closed_loop(
      sc, sc.controller.algorithm, given, false,
      abs_hil::StopReferences{2.0 * a.record.oracle_distance_m, 3.0 * a.record.actuator_bound_distance_m});
  ASSERT_TRUE(b.completed);
  EXPECT_EQ(b.record.oracle_distance_m, 2.0 * a.record.oracle_distance_m);
  EXPECT_NEAR(b.record.oracle_ratio, 0.5 * a.record.oracle_ratio, 1e-12);
  EXPECT_EQ(b.record.actuator_bound_distance_m, 3.0 * a.record.actuator_bound_distance_m);
  EXPECT_NEAR(b.record.actuator_bound_ratio, a.record.actuator_bound_ratio / 3.0, 1e-12);
  abs_hil::RunRecord same = b.record;
  same.oracle_distance_m = a.record.oracle_distance_m;
  same.oracle_ratio = a.record.oracle_ratio;
  same.actuator_bound_distance_m = a.record.actuator_bound_distance_m;
  same.actuator_bound_ratio = a.record.actuator_bound_ratio;
  EXPECT_EQ(abs_hil::to_json(same), abs_hil::to_json(a.record));
}

TEST(LoopDriver, ALinkFailureEndsTheRunWithItsReason) {
  const abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/dry.toml");
  abs_hil::RunOptions opt;
  RecordingLink link(sc, opt, 250);
  const abs_hil::LoopResult res = abs_hil::run_closed_loop(sc, sc.controller.algorithm, link, false);
  EXPECT_FALSE(res.completed);
  EXPECT_EQ(res.periods, 250u);
  EXPECT_EQ(res.failure, "link failed at period 250");
  EXPECT_EQ(link.exchanges, 250u);
}

}  // namespace
