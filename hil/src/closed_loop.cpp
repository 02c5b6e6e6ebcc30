#include "abs_hil/closed_loop.hpp"
#include "abs_hil/trace.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

namespace abs_hil {

using abs_plant::Scenario;
using abs_plant::ScenarioError;

namespace {

struct NumberKey {
  double lo, hi;
  std::function<void(abs_bcu_params_t&, double, bool qlf)> apply;
};

uint16_t periods_of(double seconds, double dt) {
  double n = std::round(seconds / dt);
  return static_cast<uint16_t>(std::min(std::max(n, 1.0), 65535.0));
}

// Every [controller] number the firmware takes, with its allowed range.
std::map<std::string, NumberKey> number_keys(double dt) {
  return {
      {"c1", {1e-6, 1e4, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.qlf.c1 : p.blf.c1) = float(v); }}},
      {"r1", {0, 1e7, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.qlf.r1 : p.blf.r1) = float(v); }}},
      {"d1_min", {-1e4, 0, [](abs_bcu_params_t& p, double v, bool) { p.blf.d1_min = p.qlf.d1_min = float(v); }}},
      {"d1_max", {0, 1e4, [](abs_bcu_params_t& p, double v, bool) { p.blf.d1_max = p.qlf.d1_max = float(v); }}},
      {"csmc_c", {0, 1e3, [](abs_bcu_params_t& p, double v, bool) { p.csmc.c = float(v); }}},
      {"eps1", {1e-3, 1e5, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.bs.c2 : p.csmc.eps1) = float(v); }}},
      {"eps2", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.csmc.eps2 = float(v); }}},
      {"phi", {1, 1e8, [](abs_bcu_params_t& p, double v, bool) { p.csmc.phi = float(v); }}},
      {"r2", {0, 1e6, [](abs_bcu_params_t& p, double v, bool q) { (q ? p.bs.r2 : p.csmc.r2) = float(v); }}},
      {"d2_min", {-1e9, 0, [](abs_bcu_params_t& p, double v, bool) { p.csmc.d2_min = p.bs.d2_min = float(v); }}},
      {"d2_max", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.csmc.d2_max = p.bs.d2_max = float(v); }}},
      {"kp", {0, 1e10, [](abs_bcu_params_t& p, double v, bool) { p.pid.kp = float(v); }}},
      {"ki", {0, 1e12, [](abs_bcu_params_t& p, double v, bool) { p.pid.ki = float(v); }}},
      {"kd", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.pid.kd = float(v); }}},
      {"pi_kp", {1e-3, 1e5, [](abs_bcu_params_t& p, double v, bool) { p.pi.kp = float(v); }}},
      {"pi_ki", {0, 1e7, [](abs_bcu_params_t& p, double v, bool) { p.pi.ki = float(v); }}},
      {"smc_k", {0, 1e9, [](abs_bcu_params_t& p, double v, bool) { p.smc.k = float(v); }}},
      {"etm_zeta", {0, 2000, [](abs_bcu_params_t& p, double v, bool) { p.etm.zeta = float(v); }}},
      {"etm_theta", {0, 10, [](abs_bcu_params_t& p, double v, bool) { p.etm.theta = float(v); }}},
      {"etm_gamma", {0, 2000, [](abs_bcu_params_t& p, double v, bool) { p.etm.gamma = float(v); }}},
      {"heartbeat_s", {dt, 60, [dt](abs_bcu_params_t& p, double v, bool) { p.etm.heartbeat_periods = periods_of(v, dt); }}},
      {"min_interval_s", {dt, 1, [dt](abs_bcu_params_t& p, double v, bool) { p.etm.min_interval_periods = periods_of(v, dt); }}},
      {"onset_time_s", {0, 5, [](abs_bcu_params_t& p, double v, bool) { p.onset_time_s = float(v); }}},
      {"handover_speed_mps", {1, 30, [](abs_bcu_params_t& p, double v, bool) { p.handover_speed_mps = float(v); }}},
      {"escalate", {0, 1, [](abs_bcu_params_t& p, double v, bool) { p.escalate_reference = v >= 0.5; }}},
      {"escalate_d1_s", {1e-3, 10, [](abs_bcu_params_t& p, double v, bool) { p.escalate_d1_s = float(v); }}},
  };
}

abs_tyre_params_t nominal_tyre(const abs_plant::TyreModel& t) {
  abs_tyre_params_t p{};
  switch (t.kind) {
    case abs_plant::TyreKind::burckhardt:
      p.kind = ABS_TYRE_BURCKHARDT;
      p.c1 = float(t.c1); p.c2 = float(t.c2); p.c3 = float(t.c3);
      break;
    case abs_plant::TyreKind::pacejka:
      p.kind = ABS_TYRE_PACEJKA;
      p.B = float(t.B); p.C = float(t.C); p.D = float(t.D); p.E = float(t.E);
      break;
    case abs_plant::TyreKind::paper_literal:  // D sin(C atan(B lambda)) is Pacejka with E = 0
      p.kind = ABS_TYRE_PACEJKA;
      p.B = float(t.B); p.C = float(t.C); p.D = float(t.D); p.E = 0.0f;
      break;
  }
  return p;
}

}  // namespace

abs_bcu_params_t bcu_params_from_scenario(const Scenario& sc, const std::string& algorithm) {
  abs_algorithm_t alg;
  if (!abs_algorithm_from_name(algorithm.c_str(), &alg))
    throw ScenarioError(sc.source_path, "controller.algorithm",
                        "unknown algorithm '" + algorithm + "' (pid qlf blf bsmc nsmc nsmcf nsmcr)");
  abs_bcu_params_t p;
  abs_bcu_default_params(&p, alg);
  const auto& a = sc.aircraft;
  p.n_wheels = static_cast<uint16_t>(a.n_wheels);
  p.model.mass_kg = float(a.mass);
  p.model.g_mps2 = float(a.g);
  p.model.rho = float(a.rho);
  p.model.cy = float(a.cy);
  p.model.sy_m2 = float(a.sy);
  p.model.a_m = float(a.a);
  p.model.b_m = float(a.b);
  p.model.hc_m = float(a.hc);
  p.model.wheel_radius_m = float(a.wheel_radius);
  p.model.wheel_inertia = float(a.wheel_inertia);
  p.model.wheel_damping = float(a.wheel_damping);
  p.model.kb = float(a.kb);
  p.model.cb = float(a.cb);
  p.model.l0 = float(a.l0);
  // The runway the crew declares (Table 1 curves); by default the true first segment.
  const std::string& d = sc.controller.declared_runway;
  if (d == "dry") p.model.tyre = abs_tyre_dry_asphalt();
  else if (d == "wet") p.model.tyre = abs_tyre_wet_asphalt();
  else if (d == "icy") p.model.tyre = abs_tyre_ice();
  else p.model.tyre = nominal_tyre(sc.runway.front().tyre);
  p.p_max_pa = float(a.p_max);
  p.pid.out_max = float(a.p_max);
  p.u_max_radps = float(a.w_max);
  p.lambda_d = float(sc.controller.lambda_d);
  p.lambda_p = float(sc.controller.lambda_p);
  p.lambda_auto = sc.controller.lambda_auto;
  const bool qlf = alg == ABS_ALG_QLF;
  const auto keys = number_keys(sc.simulation.bcu_period_s);
  for (const auto& [k, v] : sc.controller.numbers) {
    auto it = keys.find(k);
    if (it == keys.end())
      throw ScenarioError(sc.source_path, "controller." + k, "not a firmware parameter");
    if (!(v >= it->second.lo && v <= it->second.hi)) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "must be in [%g, %g], got %g", it->second.lo, it->second.hi, v);
      throw ScenarioError(sc.source_path, "controller." + k, buf);
    }
    it->second.apply(p, v, qlf);
  }
  abs_bcu_t probe;
  if (!abs_bcu_init(&probe, &p))
    throw ScenarioError(sc.source_path, "controller",
                        "the firmware refused this parameter set (see docs/control-law.md for the valid ranges)");
  return p;
}

LoopResult run_closed_loop(const Scenario& sc, const std::string& alg, BcuLink& link, bool progress) {
  const double dt = sc.simulation.bcu_period_s;
  const int n = sc.aircraft.n_wheels;
  abs_plant::Plant plant(sc);
  PlantNodes nodes(n);
  FaultInjector faults(sc.faults, dt, sc.sensors.seed);  // [[fault]] entries (docs/scenarios.md)
  const double nan = std::nan("");
  Scorer scorer(sc, alg, sc.controller.lambda_auto ? nan : sc.controller.lambda_d,
                sc.controller.lambda_auto ? nan : sc.controller.lambda_p);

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
    }
    abs_plant::SensorReadings r = plant.measure();
    unsigned bits = 0, cmd_frames = 0;
    if (faults.any()) faults.sensors(r);
    rx = nodes.sensor_frames(r, true);
    if (faults.any()) rx = faults.to_bcu(rx);
    for (const abs_can_frame_t& f : rx) bits += frame_bits(f);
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
  return res;
}

InProcessLink::InProcessLink(const Scenario& sc, const abs_bcu_params_t& params, const RunOptions& opt)
    : params_(params),
      opt_(opt),
      n_(sc.aircraft.n_wheels),
      dt_(float(sc.simulation.bcu_period_s)),
      g2_(float(sc.aircraft.cb * sc.aircraft.l0 / (2.0 * M_PI))) {
  static_assert(sizeof(abs_bcu_t) < 8192, "BCU state should stay small");
  abs_bcu_init(&bcu_, &params_);
  if (opt_.trace) write_trace_header(*opt_.trace, n_);
}

void InProcessLink::restart_bcu() { abs_bcu_init(&bcu_, &params_); }

bool InProcessLink::exchange(uint64_t, const abs_plant::PlantState&, const std::vector<abs_can_frame_t>& to_bcu,
                             std::vector<abs_can_frame_t>& from_bcu) {
  for (const abs_can_frame_t& f : to_bcu) abs_bcu_rx_frame(&bcu_, &f);
  n_out_ = abs_bcu_step(&bcu_, dt_, out_, 4);
  from_bcu.assign(out_, out_ + n_out_);
  return true;
}

void InProcessLink::period_done(const PeriodDone& d) {
  if (opt_.on_period) opt_.on_period(PeriodView{d.k, d.st, bcu_, d.nodes, out_, n_out_, d.faults});
  if (opt_.trace && (d.k % static_cast<uint64_t>(std::max(1, opt_.trace_every)) == 0)) {
    TraceBcuSignals sig[4];
    for (int w = 0; w < n_; ++w) {
      const abs_bcu_channel_signals_t& g = bcu_.ch[w].sig;
      sig[w] = TraceBcuSignals{g.lambda_ref, g.x2d_pa, g.u_radps, g.d1_hat, g.d2_hat, g.f1, g.g1, g.triggered,
                               int(g.mode)};
    }
    write_trace_row(*opt_.trace, d.st, n_, d.held, sig, g2_);
  }
}

RunRecord run_in_process(const Scenario& sc_in, const RunOptions& opt) {
  Scenario sc = sc_in;
  if (opt.substeps > 0) sc.simulation.substeps = opt.substeps;
  const std::string alg = opt.algorithm.empty() ? sc.controller.algorithm : opt.algorithm;
  InProcessLink link(sc, bcu_params_from_scenario(sc, alg), opt);
  return run_closed_loop(sc, alg, link, opt.progress).record;
}

}  // namespace abs_hil
