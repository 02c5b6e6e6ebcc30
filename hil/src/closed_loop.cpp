// The closed loop, once (hil/include/abs_hil/closed_loop.hpp), and its in-process link.
#include "abs_hil/closed_loop.hpp"
#include "abs_hil/properties.hpp"
#include "abs_hil/trace.hpp"

#include <algorithm>
#include <cmath>

namespace abs_hil {

double technique_demand_pa(const Scenario& sc) {
  if (sc.pilot.caution_max_demand_pa >= 0.0) return sc.pilot.caution_max_demand_pa;
  const std::string& d = sc.controller.declared_runway;
  // without a declared condition, the slickest segment's: the crew plans on
  // the worst third of the runway reported to it
  const RunwayClass c = d == "dry"   ? RunwayClass::dry
                        : d == "wet" ? RunwayClass::wet
                        : d == "icy" ? RunwayClass::icy
                                     : classify_runway(sc);
  switch (c) {
    case RunwayClass::dry: return 3.0e6;
    case RunwayClass::wet: return 2.0e6;
    case RunwayClass::icy: return 0.2e6;
  }
  return 0.2e6;
}

void ReactingPilot::see(double t, bool status_seen, uint16_t status_word, uint32_t status_age_periods,
                        abs_plant::Plant& plant) {
  if (!status_seen && status_age_periods <= kStatusSilentPeriods) return;  // a BCU never heard is silent too
  if (limiting_ && !std::isnan(release_until_) && t >= release_until_ - 1e-9) {
    release_until_ = std::nan("");
    plant.set_demand_limit(limit_pa_);  // the drill's release done: the technique's pedal
  }
  // the caution with anti-skid inoperative, or the BCU silent for 100 ms (the
  // cockpit's own annunciation of a lost BCU_STATUS)
  const bool inop = ((status_word & ABS_STATUS_MANUAL) != 0u && (status_word & ABS_STATUS_CAUTION) != 0u) ||
                    status_age_periods > kStatusSilentPeriods;
  if (inop != limiting_) {
    if (std::isnan(since_)) since_ = t;  // the state the pilot has not acted on yet, since
  } else {
    since_ = std::nan("");  // gone before the pilot acted
    return;
  }
  if (t - since_ < reaction_s_ - 1e-9) return;
  limiting_ = inop;
  since_ = std::nan("");
  const bool release = limiting_ && release_s_ > 0.0;
  release_until_ = release ? t + release_s_ : std::nan("");
  plant.set_demand_limit(!limiting_ ? 1e300 : release ? 0.0 : limit_pa_);
  if (limiting_ && std::isnan(reacted_s_)) reacted_s_ = t;
}

LoopResult run_closed_loop(const Scenario& sc, const std::string& alg, BcuLink& link, bool progress,
                           StopReferences refs) {
  const double dt = sc.simulation.bcu_period_s;
  const int n = sc.aircraft.n_wheels;
  abs_plant::Plant plant(sc);
  PlantNodes nodes(n);
  nodes.set_fallback(emac_fallback_of(sc));
  FaultInjector faults(sc.faults, dt, sc.sensors.seed);  // [[fault]] entries (docs/scenarios.md)
  const double nan = std::nan("");
  Scorer scorer(sc, alg, sc.controller.lambda_auto ? nan : sc.controller.lambda_d,
                sc.controller.lambda_auto ? nan : sc.controller.lambda_p, refs);

  ReactingPilot pilot(sc.pilot.caution_reaction_s, technique_demand_pa(sc), sc.pilot.caution_release_s);
  LoopResult res;
  const uint64_t max_periods = static_cast<uint64_t>(std::ceil(sc.t_max / dt));
  bool stopped = false;
  abs_plant::PlantState prev = plant.state();
  int last_progress = -1;
  std::vector<abs_can_frame_t> rx, tx;
  rx.reserve(16);
  tx.reserve(16);
  uint64_t k = 0;
  for (; k < max_periods; ++k) {
    const abs_plant::PlantState st = plant.state();
    if (st.V < sc.aircraft.stop_speed) { stopped = true; break; }
    if (faults.any()) {
      faults.begin_period(st.t);
      faults.plant(plant);
      if (faults.restart_bcu()) link.restart_bcu();
      link.hang_bcu(faults.bcu_hung());
    }
    abs_plant::SensorReadings r = plant.measure();
    unsigned bits = 0, cmd_frames = 0;
    if (faults.any()) faults.sensors(r);
    rx = nodes.sensor_frames(r, r.weight_on_wheels_valid && r.weight_on_wheels > 0.5);
    if (faults.any()) rx = faults.to_bcu(rx);
    for (const abs_can_frame_t& f : rx) bits += frame_bits(f);
    nodes.hear(rx);
    tx.clear();
    if (!link.exchange(k, st, rx, tx)) {
      if (progress) end_progress();
      res.failure = link.failure();
      res.periods = k;
      return res;
    }
    auto deliver = [&](const abs_can_frame_t& f) {
      bits += frame_bits(f);
      if (f.id == ABS_ID_BCU_CMD_A || f.id == ABS_ID_BCU_CMD_B) ++cmd_frames;
      nodes.receive(f);
    };
    if (faults.any()) {
      for (const abs_can_frame_t& f : faults.to_plant(tx)) deliver(f);
    } else {
      for (const abs_can_frame_t& f : tx) deliver(f);
    }
    double held[abs_plant::kMaxWheels] = {0, 0, 0, 0};
    for (int w = 0; w < n; ++w) {
      held[w] = nodes.held_command(w);
      plant.set_motor_command(w, held[w]);
    }
    pilot.see(st.t, nodes.status_seen(), nodes.status_seen() ? nodes.status().status_word : 0u, nodes.status_age(),
              plant);
    scorer.sample(st, held, nodes.status_seen() ? nodes.status().wheel_modes : 0u, bits, cmd_frames,
                  nodes.status_seen() ? nodes.status().status_word : 0u);
    link.period_done(PeriodDone{k, st, held, nodes, faults, tx});
    if (progress) show_progress(last_progress, st, sc.v0);
    prev = st;
    plant.step(dt);
  }
  if (progress) end_progress();
  abs_plant::PlantState end = plant.state();
  if (stopped && prev.V > end.V) {
    // interpolate to the instant V crossed the stop speed
    double f = (prev.V - sc.aircraft.stop_speed) / (prev.V - end.V);
    end.s = prev.s + f * (end.s - prev.s);
    end.t = prev.t + f * (end.t - prev.t);
  }
  res.completed = true;
  res.periods = k;
  res.record = scorer.finish(end, stopped);
  res.record.pilot_reacted_s = pilot.reacted_s();
  return res;
}

}  // namespace abs_hil
