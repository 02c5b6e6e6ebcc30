// Benchmark of one BCU period (not a test): two wheels, NSMCR, dry runway.
// Records the frames a real closed-loop stop puts on the bus, then replays
// them into a fresh BCU and times its period: the BCU task of every target
// (hal/app/bcu_task.c: drain, step, send, fault output) on the loop HAL.
//   abs-bench-bcu [SCENARIO] [--repeats N]
// Under callgrind, count instructions per period with
//   valgrind --tool=callgrind --toggle-collect=abs_bench_replay abs-bench-bcu
// and divide the total by the periods printed (docs/performance.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "abs_hil/closed_loop.hpp"

extern "C" {
#include "app/bcu_task.h"
#include "loop_hal.h"
}

namespace {

struct Period {
  std::vector<abs_can_frame_t> rx;
};

// noinline so that callgrind can toggle collection on exactly this function
__attribute__((noinline)) uint64_t abs_bench_replay(abs_bcu_task_t* task, const std::vector<Period>& periods) {
  uint64_t sent = 0;
  abs_can_frame_t out[4];
  for (const Period& p : periods) {
    for (const abs_can_frame_t& f : p.rx) (void)abs_loop_hal_put(&f);
    abs_bcu_task_period(task, 1e-3f);
    sent += abs_loop_hal_take(out, 4);
  }
  return sent;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = std::string(ABS_SCENARIO_DIR) + "/dry.toml";
  int repeats = 21;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else scenario = argv[i];
  }
  abs_hil::Scenario sc;
  try {
    sc = abs_hil::load_scenario(scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abs-bench-bcu: %s\n", e.what());
    return 2;
  }
  const abs_bcu_params_t bp = abs_hil::bcu_params_from_scenario(sc, "nsmcr");
  // 1. record the bus traffic of a real stop
  abs_bcu_t bcu;
  abs_bcu_task_t task;
  abs_can_frame_t tx[4];
  abs_bcu_init(&bcu, &bp);
  abs_loop_hal_reset();
  abs_bcu_task_init(&task, &bcu, tx, 4u, ABS_LOOP_HAL_QUEUE);
  abs_plant::Plant plant(sc);
  abs_hil::PlantNodes nodes(sc.aircraft.n_wheels);
  nodes.set_fallback(abs_hil::emac_fallback_of(sc));
  std::vector<Period> periods;
  const double dt = sc.simulation.bcu_period_s;
  while (plant.state().V > sc.aircraft.stop_speed && plant.state().t < sc.t_max) {
    Period p;
    p.rx = nodes.sensor_frames(plant.measure(), true);
    for (const auto& f : p.rx) (void)abs_loop_hal_put(&f);
    abs_bcu_task_period(&task, float(dt));
    abs_can_frame_t out[4];
    uint16_t n = abs_loop_hal_take(out, 4);
    for (uint16_t k = 0; k < n; ++k) nodes.receive(out[k]);
    for (int w = 0; w < sc.aircraft.n_wheels; ++w) plant.set_motor_command(w, nodes.held_command(w));
    plant.step(dt);
    periods.push_back(std::move(p));
  }
  // 2. replay into a fresh BCU, timed
  std::vector<double> ns_per_period;
  uint64_t sent = 0;
  for (int r = 0; r < repeats; ++r) {
    abs_bcu_init(&bcu, &bp);
    abs_loop_hal_reset();
    auto t0 = std::chrono::steady_clock::now();
    sent = abs_bench_replay(&task, periods);
    auto t1 = std::chrono::steady_clock::now();
    ns_per_period.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / double(periods.size()));
  }
  std::sort(ns_per_period.begin(), ns_per_period.end());
  std::printf("periods %zu  frames sent %llu  repeats %d\n", periods.size(), (unsigned long long)sent, repeats);
  std::printf("ns per BCU period (the BCU task: drain, step, send; 2 wheels, nsmcr): median %.1f  min %.1f  max %.1f\n",
              ns_per_period[ns_per_period.size() / 2], ns_per_period.front(), ns_per_period.back());
  return 0;
}
