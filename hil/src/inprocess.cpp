// The in-process link (hil/include/abs_hil/closed_loop.hpp): the one BCU task
// of every target (hal/app/bcu_task.c) stepped on the loop HAL (hal/loop).
#include "abs_hil/closed_loop.hpp"
#include "abs_hil/trace.hpp"

#include <algorithm>
#include <cmath>

extern "C" {
#include "loop_hal.h"
}

namespace abs_hil {

InProcessLink::InProcessLink(const Scenario& sc, const abs_bcu_params_t& params, const RunOptions& opt)
    : params_(params),
      opt_(opt),
      n_(sc.aircraft.n_wheels),
      dt_(float(sc.simulation.bcu_period_s)),
      g2_(float(sc.aircraft.cb * sc.aircraft.l0 / (2.0 * M_PI))) {
  static_assert(sizeof(abs_bcu_t) < 8192, "BCU state should stay small");
  abs_bcu_init(&bcu_, &params_);
  abs_loop_hal_reset();
  abs_bcu_task_init(&task_, &bcu_, tx_, kTxCap, ABS_LOOP_HAL_QUEUE);
  if (opt_.trace) write_trace_header(*opt_.trace, n_);
}

void InProcessLink::restart_bcu() {
  hung_ = false;                         // a watchdog reset ends a hang: a restart, not an overrun
  (void)hal_time_take_overruns();        // the chip's reset clears what its timer had seen
  abs_bcu_init(&bcu_, &params_);
}

void InProcessLink::hang_bcu(bool hung) {
  if (hung_ && !hung) abs_loop_hal_overrun();
  hung_ = hung;
}

bool InProcessLink::exchange(uint64_t, const abs_plant::PlantState&, const std::vector<abs_can_frame_t>& to_bcu,
                             std::vector<abs_can_frame_t>& from_bcu) {
  if (hung_) {  // bcu_hang: no frame taken in, none sent, no step
    n_out_ = 0;
    from_bcu.clear();
    return true;
  }
  for (const abs_can_frame_t& f : to_bcu) {
    if (!abs_loop_hal_put(&f)) {
      failure_ = "the loop HAL's queue to the BCU is full (more than 64 frames in one period)";
      return false;
    }
  }
  abs_bcu_task_period(&task_, dt_);  // drain, step, send, fault output: as on every target
  n_out_ = abs_loop_hal_take(out_, kOutCap);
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
    write_trace_row(*opt_.trace, d.st, n_, d.held, sig, g2_,
                    d.nodes.status_seen() && (d.nodes.status().status_word & ABS_STATUS_CAUTION) != 0u);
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
