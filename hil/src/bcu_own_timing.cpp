#include "abs_hil/bcu_own_timing.hpp"

#include <cinttypes>
#include <cstdio>

#include "abs_hil/rt_timing.hpp"

namespace abs_hil {

BcuOwnSamples::BcuOwnSamples(size_t reserve_periods) {
  cost_us_.reserve(reserve_periods);
  answer_us_.reserve(reserve_periods);
}

void BcuOwnSamples::add(int64_t cost_ns, int64_t answer_ns, bool answered) {
  ++periods_;
  if (!answered) ++unanswered_;
  // beyond the reserve (a run longer than it) the counts go on, the percentiles keep the first periods
  if (cost_us_.size() < cost_us_.capacity()) cost_us_.push_back(static_cast<float>(cost_ns) / 1000.0f);
  if (answered && answer_us_.size() < answer_us_.capacity())
    answer_us_.push_back(static_cast<float>(answer_ns) / 1000.0f);
}

BcuOwnTiming BcuOwnSamples::summary() const {
  BcuOwnTiming t;
  t.periods = periods_;
  t.unanswered = unanswered_;
  const std::vector<double> c(cost_us_.begin(), cost_us_.end()), a(answer_us_.begin(), answer_us_.end());
  t.cost_p50_us = percentile(c, 0.50);
  t.cost_p99_us = percentile(c, 0.99);
  t.cost_max_us = percentile(c, 1.0);
  t.answer_p50_us = percentile(a, 0.50);
  t.answer_p99_us = percentile(a, 0.99);
  t.answer_max_us = percentile(a, 1.0);
  return t;
}

void judge_bcu_own(BcuOwnTiming& t) {
  const BcuOwnLimits& l = t.limits;
  char b[200];
  t.reasons.clear();
  if (t.periods == 0) t.reasons.push_back("the BCU stepped no period on a tick");
  if (t.cost_p99_us > l.max_cost_p99_us) {
    std::snprintf(b, sizeof b, "BCU cost per period p99 %.0f us (limit %.0f us)", t.cost_p99_us, l.max_cost_p99_us);
    t.reasons.push_back(b);
  }
  if (t.answer_p50_us > l.max_answer_p50_us) {
    std::snprintf(b, sizeof b, "BCU answer time p50 %.0f us (limit %.0f us)", t.answer_p50_us, l.max_answer_p50_us);
    t.reasons.push_back(b);
  }
  if (t.periods > 0 && t.answer_p50_us < 0.0) t.reasons.push_back("the BCU answered no period");
  if (t.unanswered > l.max_unanswered) {
    std::snprintf(b, sizeof b, "%" PRIu64 " of %" PRIu64 " periods stepped without their answer sent (limit %" PRIu64 ")",
                  t.unanswered, t.periods, l.max_unanswered);
    t.reasons.push_back(b);
  }
  t.valid = t.reasons.empty();
}

Json bcu_own_json(const BcuOwnTiming& t) {
  Json o;
  o["verdict"] = t.valid ? "valid" : "failed";
  o["reasons"] = t.reasons;
  o["periods"] = t.periods;
  o["unanswered"] = t.unanswered;
  o["cost_p50_us"] = json_fixed(t.cost_p50_us, 2);
  o["cost_p99_us"] = json_fixed(t.cost_p99_us, 2);
  o["cost_max_us"] = json_fixed(t.cost_max_us, 2);
  o["answer_p50_us"] = json_fixed(t.answer_p50_us, 2);
  o["answer_p99_us"] = json_fixed(t.answer_p99_us, 2);
  o["answer_max_us"] = json_fixed(t.answer_max_us, 2);
  o["test_burn_us"] = json_fixed(t.burn_us, 1);
  o["test_drop_every"] = t.drop_every;
  Json lim;
  lim["max_cost_p99_us"] = json_number(t.limits.max_cost_p99_us, 6);
  lim["max_answer_p50_us"] = json_number(t.limits.max_answer_p50_us, 6);
  lim["max_unanswered"] = t.limits.max_unanswered;
  o["limits"] = lim;
  return o;
}

bool bcu_own_from_json(const Json& j, BcuOwnTiming* t, std::string* err) {
  try {
    BcuOwnTiming r;
    r.periods = j.at("periods").get<uint64_t>();
    r.unanswered = j.at("unanswered").get<uint64_t>();
    auto num = [&](const char* k) { return j.at(k).is_null() ? -1.0 : j.at(k).get<double>(); };
    r.cost_p50_us = num("cost_p50_us");
    r.cost_p99_us = num("cost_p99_us");
    r.cost_max_us = num("cost_max_us");
    r.answer_p50_us = num("answer_p50_us");
    r.answer_p99_us = num("answer_p99_us");
    r.answer_max_us = num("answer_max_us");
    r.burn_us = num("test_burn_us");
    r.drop_every = j.at("test_drop_every").get<uint64_t>();
    *t = r;
    return true;
  } catch (const std::exception& e) {
    *err = e.what();
    return false;
  }
}

std::string bcu_own_line(const BcuOwnTiming& t) {
  char b[400];
  std::snprintf(b, sizeof b,
                "cost per period p50 %.0f us p99 %.0f us max %.0f us; answer p50 %.0f us p99 %.0f us max %.0f us; "
                "%" PRIu64 " of %" PRIu64 " periods unanswered%s",
                t.cost_p50_us, t.cost_p99_us, t.cost_max_us, t.answer_p50_us, t.answer_p99_us, t.answer_max_us,
                t.unanswered, t.periods,
                t.burn_us > 0.0 || t.drop_every > 0 ? "; TEST HOOKS ON (--test-burn-us / --test-drop-every)" : "");
  std::string s = std::string("  BCU's own figures: ") + (t.valid ? "valid (" : "FAILED - the BCU itself missed its limits (") +
                  b + ")\n";
  for (const std::string& r : t.reasons) s += "    - " + r + "\n";
  return s;
}

}  // namespace abs_hil
