// The timing judges of a real-time run, limit by limit (docs/hil.md "Timing
// verdict" and "The BCU's own figures"): abs_hil::judge in harness mode (each
// limit just under and just over; the free-running limits are in
// test_slcan_free_running.cpp) and abs_hil::judge_bcu_own with the samples
// abs-bcu keeps.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "abs_hil/bcu_own_timing.hpp"
#include "abs_hil/rt_timing.hpp"

namespace {

// A clean harness-mode run of 10,000 periods.
abs_hil::RtTiming clean_run() {
  abs_hil::RtTiming t;
  t.periods = 10000;
  t.period_us = 1000.0;
  t.latency_samples = 10000;
  t.latency_p50_us = 40.0;
  t.latency_p99_us = 120.0;
  t.longest_stall_ms = 1.0;
  return t;
}

bool has_reason(const abs_hil::RtTiming& t, const std::string& text) {
  for (const std::string& r : t.reasons)
    if (r.find(text) != std::string::npos) return true;
  return false;
}

struct Case {
  const char* name;
  std::function<void(abs_hil::RtTiming&)> at_limit, over_limit;
  const char* reason;
};

}  // namespace

TEST(HarnessVerdict, CleanRunIsValid) {
  abs_hil::RtTiming t = clean_run();
  abs_hil::judge(t);
  EXPECT_TRUE(t.valid) << (t.reasons.empty() ? "" : t.reasons[0]);
  EXPECT_NE(abs_hil::verdict_line(t).find("timing: valid"), std::string::npos);
}

// Every harness-mode limit: at the limit the run is valid, just over it degraded with its reason.
TEST(HarnessVerdict, EachLimitAtAndJustOver) {
  const Case cases[] = {
      {"deadline misses (plant stalls) 1 %", [](abs_hil::RtTiming& t) { t.plant_stalls = 100; },
       [](abs_hil::RtTiming& t) { t.plant_stalls = 101; }, "deadline misses 1.01 %"},
      {"late answers 0.5 %", [](abs_hil::RtTiming& t) { t.late_answers = 50; t.longest_late_run = 1; },
       [](abs_hil::RtTiming& t) { t.late_answers = 51; t.longest_late_run = 1; }, "late answers 0.51 %"},
      {"late answers in a row 4", [](abs_hil::RtTiming& t) { t.late_answers = 4; t.longest_late_run = 4; },
       [](abs_hil::RtTiming& t) { t.late_answers = 5; t.longest_late_run = 5; }, "5 late answers in a row"},
      {"plant stall 50 ms", [](abs_hil::RtTiming& t) { t.plant_stalls = 1; t.longest_stall_ms = 50.0; },
       [](abs_hil::RtTiming& t) { t.plant_stalls = 1; t.longest_stall_ms = 50.5; }, "a plant stall of 50.5 ms"},
      {"paused 1 % of the run", [](abs_hil::RtTiming& t) { t.plant_stalls = 2; t.paused_ms = 100.0; },
       [](abs_hil::RtTiming& t) { t.plant_stalls = 2; t.paused_ms = 101.0; }, "the plant paused 1.01 %"},
      {"latency p99 500 us", [](abs_hil::RtTiming& t) { t.latency_p99_us = 500.0; },
       [](abs_hil::RtTiming& t) { t.latency_p99_us = 501.0; }, "latency p99 501 us"},
      {"BCU timer steps 0", [](abs_hil::RtTiming&) {}, [](abs_hil::RtTiming& t) { t.bcu_timer_steps = 1; },
       "the BCU stepped 1 periods without a tick"},
      {"answers measured", [](abs_hil::RtTiming&) {}, [](abs_hil::RtTiming& t) { t.latency_samples = 0; },
       "no answer measured"},
  };
  for (const Case& c : cases) {
    abs_hil::RtTiming at = clean_run();
    c.at_limit(at);
    abs_hil::judge(at);
    EXPECT_TRUE(at.valid) << c.name << ": at the limit: " << (at.reasons.empty() ? "" : at.reasons[0]);
    abs_hil::RtTiming over = clean_run();
    c.over_limit(over);
    abs_hil::judge(over);
    EXPECT_FALSE(over.valid) << c.name << ": over the limit";
    EXPECT_TRUE(has_reason(over, c.reason)) << c.name << ": no reason '" << c.reason << "' in "
                                            << abs_hil::verdict_line(over);
    EXPECT_NE(abs_hil::verdict_line(over).find("DEGRADED"), std::string::npos) << c.name;
  }
}

TEST(HarnessVerdict, MissesAddUpAcrossKinds) {
  abs_hil::RtTiming t = clean_run();
  t.plant_stalls = 60;
  t.late_answers = 41;  // each kind within its own limit, together 1.01 %
  t.longest_late_run = 2;
  abs_hil::judge(t);
  EXPECT_EQ(t.deadline_misses, 101u);
  EXPECT_FALSE(t.valid);
  EXPECT_TRUE(has_reason(t, "deadline misses 1.01 %"));
}

TEST(HarnessVerdict, NoPeriodIsDegraded) {
  abs_hil::RtTiming t;
  abs_hil::judge(t);
  EXPECT_FALSE(t.valid);
  EXPECT_TRUE(has_reason(t, "no period ran"));
}

namespace {
abs_hil::BcuOwnTiming clean_bcu() {
  abs_hil::BcuOwnTiming t;
  t.periods = 10000;
  t.cost_p50_us = 8;
  t.cost_p99_us = 30;
  t.cost_max_us = 700;  // one page fault: the maximum is printed, not judged
  t.answer_p50_us = 10;
  t.answer_p99_us = 40;
  t.answer_max_us = 5000;
  return t;
}
}  // namespace

TEST(BcuOwnVerdict, EachLimit) {
  abs_hil::BcuOwnTiming ok = clean_bcu();
  abs_hil::judge_bcu_own(ok);
  EXPECT_TRUE(ok.valid) << (ok.reasons.empty() ? "" : ok.reasons[0]);
  ok.cost_p99_us = 400.0;
  ok.answer_p50_us = 400.0;
  ok.answer_p99_us = 3000.0;  // wall time's tail: printed, not judged
  abs_hil::judge_bcu_own(ok);
  EXPECT_TRUE(ok.valid) << "at the limits";

  abs_hil::BcuOwnTiming slow = clean_bcu();
  slow.cost_p99_us = 401.0;
  abs_hil::judge_bcu_own(slow);
  EXPECT_FALSE(slow.valid);
  EXPECT_NE(abs_hil::bcu_own_line(slow).find("BCU cost per period p99 401 us (limit 400 us)"), std::string::npos)
      << abs_hil::bcu_own_line(slow);

  abs_hil::BcuOwnTiming late = clean_bcu();
  late.answer_p50_us = 401.0;
  abs_hil::judge_bcu_own(late);
  EXPECT_FALSE(late.valid);
  EXPECT_NE(abs_hil::bcu_own_line(late).find("answer time p50 401 us (limit 400 us)"), std::string::npos);

  abs_hil::BcuOwnTiming drops = clean_bcu();
  drops.unanswered = 1;
  abs_hil::judge_bcu_own(drops);
  EXPECT_FALSE(drops.valid);
  EXPECT_NE(abs_hil::bcu_own_line(drops).find("1 of 10000 periods stepped without their answer sent"),
            std::string::npos);

  abs_hil::BcuOwnTiming none;
  abs_hil::judge_bcu_own(none);
  EXPECT_FALSE(none.valid);

  abs_hil::BcuOwnTiming silent = clean_bcu();
  silent.answer_p50_us = -1.0;  // stepped, never answered
  silent.unanswered = silent.periods;
  abs_hil::judge_bcu_own(silent);
  EXPECT_FALSE(silent.valid);
}

TEST(BcuOwnVerdict, SamplesSummaryAndJsonRoundTrip) {
  abs_hil::BcuOwnSamples s(1000);
  for (int k = 0; k < 1000; ++k) {
    const bool answered = k % 100 != 7;  // 10 unanswered
    s.add((k == 500 ? 900 : 10) * 1000LL, (k % 2 == 0 ? 600 : 20) * 1000LL, answered);
  }
  abs_hil::BcuOwnTiming t = s.summary();
  EXPECT_EQ(t.periods, 1000u);
  EXPECT_EQ(t.unanswered, 10u);
  EXPECT_NEAR(t.cost_p50_us, 10.0, 1e-3);
  EXPECT_NEAR(t.cost_max_us, 900.0, 1e-3);
  EXPECT_NEAR(t.cost_p99_us, 10.0, 1e-3);     // one slow period in 1000 is not the p99
  EXPECT_NEAR(t.answer_p99_us, 600.0, 1e-3);
  EXPECT_GT(t.answer_p50_us, 400.0);  // half the periods answered at 600 us: the median is over the limit
  abs_hil::judge_bcu_own(t);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.reasons.size(), 2u) << abs_hil::bcu_own_line(t);  // answer time and unanswered

  abs_hil::BcuOwnTiming back;
  std::string err;
  ASSERT_TRUE(abs_hil::bcu_own_from_json(abs_hil::bcu_own_json(t), &back, &err)) << err;
  EXPECT_EQ(back.periods, t.periods);
  EXPECT_EQ(back.unanswered, t.unanswered);
  EXPECT_NEAR(back.answer_p99_us, t.answer_p99_us, 0.01);
  EXPECT_NEAR(back.cost_max_us, t.cost_max_us, 0.01);
  abs_hil::Json broken = abs_hil::bcu_own_json(t);
  broken.erase("unanswered");
  EXPECT_FALSE(abs_hil::bcu_own_from_json(broken, &back, &err));
  EXPECT_NE(err.find("unanswered"), std::string::npos) << err;
}
