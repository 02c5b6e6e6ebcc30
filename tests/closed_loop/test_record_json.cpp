// The harness's JSON writer (abs_hil/json.hpp) and the record built on it:
// numbers as the old "%.10g" writer carried them, non-finite as null, keys in
// the contract's order, strings escaped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "abs_hil/json.hpp"
#include "abs_hil/scoring.hpp"

namespace {

using abs_hil::Json;

std::string text(const Json& j) { return j.dump(); }

// What the hand-written writer printed for a number.
std::string old_g(double v, int digits = 10) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace

TEST(JsonNumber, NonFiniteIsNull) {
  for (double v : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    EXPECT_TRUE(abs_hil::json_number(v).is_null()) << v;
    EXPECT_TRUE(abs_hil::json_fixed(v, 2).is_null()) << v;
    EXPECT_EQ(text(abs_hil::json_number(v)), "null");
  }
}

TEST(JsonNumber, TenSignificantDigitsAndIntegersStayIntegers) {
  EXPECT_EQ(text(abs_hil::json_number(1.0 / 3.0)), "0.3333333333");
  EXPECT_EQ(text(abs_hil::json_number(123456.78901234)), "123456.789");
  EXPECT_EQ(text(abs_hil::json_number(2.5e-7)), "2.5e-07");
  EXPECT_EQ(text(abs_hil::json_number(3.0)), "3");  // "%.10g" wrote 3, a reader's int
  EXPECT_EQ(text(abs_hil::json_number(-2.0)), "-2");
  EXPECT_EQ(text(abs_hil::json_number(0.99999999999)), "1");  // rounds to 10 digits first
  EXPECT_TRUE(abs_hil::json_number(1e10).is_number_float());  // "%.10g": 1e+10, a float
  EXPECT_TRUE(abs_hil::json_number(9999999999.0).is_number_integer());
  EXPECT_EQ(text(abs_hil::json_number(0.01, 6)), "0.01");
  EXPECT_EQ(text(abs_hil::json_number(500.0, 6)), "500");
}

TEST(JsonNumber, SameValueAndTypeAsTheOldWriter) {
  std::mt19937_64 rng(20261215u);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> ex(-12, 14);
  int integral = 0;
  for (int i = 0; i < 20000; ++i) {
    double v = mant(rng) * std::pow(10.0, ex(rng));
    if (i % 7 == 0) v = std::round(v);
    const std::string old = old_g(v);
    const std::string now = text(abs_hil::json_number(v));
    ASSERT_EQ(std::strtod(now.c_str(), nullptr), std::strtod(old.c_str(), nullptr)) << old << " vs " << now;
    // the old text was an integer to a reader exactly when it had no '.' and no exponent
    const bool old_int = old.find_first_of(".eE") == std::string::npos;
    ASSERT_EQ(abs_hil::json_number(v).is_number_integer(), old_int) << old << " vs " << now;
    if (old_int) {
      EXPECT_EQ(now, old == "-0" ? "0" : old);
      ++integral;
    }
  }
  EXPECT_GT(integral, 1000);
}

TEST(JsonFixed, RoundedToItsDecimalsAndAlwaysAFloat) {
  EXPECT_EQ(text(abs_hil::json_fixed(12.3456, 2)), "12.35");
  EXPECT_EQ(text(abs_hil::json_fixed(1000.0, 1)), "1000.0");
  EXPECT_EQ(text(abs_hil::json_fixed(0.0012344, 6)), "0.001234");
  EXPECT_TRUE(abs_hil::json_fixed(-1.0, 2).is_number_float());
}

TEST(JsonText, EscapesStringsAndNeverThrows) {
  Json o;
  o["s"] = std::string("a \"quoted\" back\\slash\nline\x01");
  o["bad"] = std::string("\xff\xfe");  // not UTF-8
  std::string t;
  ASSERT_NO_THROW(t = abs_hil::json_text(o));
  const Json back = Json::parse(t);
  EXPECT_EQ(back.at("s"), o.at("s"));
  EXPECT_EQ(t.back(), '\n');
}

TEST(RecordJson, ContractKeysInOrderNaNAsNull) {
  abs_hil::RunRecord r;
  r.scenario = "dry \"quoted\"";
  r.algorithm = "nsmcr";
  r.lambda_mode = "auto";
  r.lambda_d = r.lambda_p = r.max_overshoot = std::nan("");
  r.distance_m = 812.3456789012;
  r.periods = 12345;
  const std::string t = abs_hil::to_json(r);
  const Json j = Json::parse(t);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  const std::vector<std::string> want = {
      "scenario", "algorithm", "stopped", "distance_m", "stop_time_s", "oracle_distance_m", "oracle_ratio",
      "actuator_bound_distance_m", "actuator_bound_ratio",
      "lambda_mode", "lambda_d", "lambda_p", "max_slip", "max_slip_after_onset", "max_overshoot",
      "slip_rms_error", "slip_efficiency", "trigger_ratio", "chattering", "bus_load", "locked_wheel_s",
      "max_time_over_peak_s", "antiskid_time_s", "release_time_s", "reference_escalated_s", "caution_first_s",
      "caution_rises", "manual_first_s", "pilot_reacted_s", "periods", "command_frames", "transport", "mode"};
  EXPECT_EQ(keys, want);
  EXPECT_EQ(j.at("scenario"), r.scenario);
  EXPECT_TRUE(j.at("lambda_d").is_null());
  EXPECT_TRUE(j.at("release_time_s").is_null());  // NaN by default: never released
  EXPECT_NE(t.find("\"lambda_p\": null,\n"), std::string::npos) << t;
  EXPECT_NE(t.find("\"distance_m\": 812.3456789,\n"), std::string::npos) << t;
  EXPECT_NE(t.find("\"periods\": 12345,\n"), std::string::npos) << t;
  EXPECT_EQ(t.find("nan"), std::string::npos);
  // a real-time record adds the latency keys and the timing object
  r.deadline_misses = 2;
  r.latency_p99_us = 123.456;
  r.has_timing = true;
  const std::string rt_text = abs_hil::to_json(r);
  const Json rt = Json::parse(rt_text);
  // hil/run_main.sh tells a degraded run by this text in record.json
  EXPECT_NE(rt_text.find("\"verdict\": \"degraded\""), std::string::npos) << rt_text;
  EXPECT_EQ(rt.at("deadline_misses"), 2);
  EXPECT_TRUE(rt.at("timing").is_object());
  EXPECT_EQ(rt.at("timing").at("verdict"), "degraded");
  EXPECT_TRUE(rt.at("timing").at("reasons").is_array());
}
