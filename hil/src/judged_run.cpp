#include "abs_hil/judged_run.hpp"

namespace abs_hil {

bool needs_reference(const RunFacts& f, const PropertyBounds& b) {
  const bool p5 = f.ground_speed_fault && f.runway != RunwayClass::icy;
  const bool p8 = f.gap_s > 0.0 && f.gap_s <= b.gap_max_s + 1e-9;
  return p5 || p8;
}

JudgedRun run_judged(const abs_hil::Scenario& sc, const RunOptions& opt, std::optional<double> reference_m,
                     bool run_reference) {
  JudgedRun j;
  RunFacts facts = facts_from_scenario(sc);
  if (!reference_m && run_reference && needs_reference(facts)) {
    abs_hil::Scenario clean = sc;
    clean.faults.clear();
    RunOptions ro;
    ro.algorithm = opt.algorithm;
    ro.substeps = opt.substeps;
    reference_m = run_in_process(clean, ro).distance_m;
    j.reference_was_run = true;
  }
  facts.reference_distance_m = reference_m;
  j.reference_distance_m = reference_m;
  PropertyChecker checker(facts, sc.simulation.bcu_period_s);
  const int n = sc.aircraft.n_wheels;
  std::vector<double> signals;
  RunOptions o = opt;
  o.on_period = [&](const PeriodView& v) {
    if (opt.on_period) opt.on_period(v);
    // the BCU's channel signals (as in the trace) and the commands the EMACs hold
    signals.clear();
    for (int w = 0; w < n; ++w) {
      const abs_bcu_channel_signals_t& g = v.bcu.ch[w].sig;
      for (float x : {g.lambda, g.lambda_ref, g.x2d_pa, g.u_radps, g.u_sent_radps, g.d1_hat, g.d2_hat, g.e2_pa, g.f1,
                      g.g1})
        signals.push_back(static_cast<double>(x));
      signals.push_back(v.nodes.held_command(w));
    }
    PropertySample ps = sample_of(v.st, signals.data(), signals.size());
    ps.status_seen = v.nodes.status_seen();
    ps.status_word = v.nodes.status_seen() ? v.nodes.status().status_word : 0u;
    ps.status_age_periods = v.nodes.status_age();
    ps.command_lost = v.nodes.command_seen() && v.nodes.command_expired();
    for (int w = 0; w < n && w < abs_plant::kMaxWheels; ++w)
      ps.follows_pedal[static_cast<std::size_t>(w)] = v.nodes.follows_pedal(w);
    checker.sample(ps);
  };
  j.record = run_in_process(sc, o);
  j.properties = checker.finish(j.record);
  return j;
}

}  // namespace abs_hil
