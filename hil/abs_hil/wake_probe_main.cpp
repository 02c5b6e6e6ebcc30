// abs-wake-probe: the platform's real-time floor (docs/performance.md). A bare
// SCHED_FIFO thread sleeps to 1 ms absolute deadlines for --seconds and counts
// how late it wakes, placed the way abs-hil places a real-time run (--cpu auto:
// on the CPU another process keeps busy, else kept awake by a SCHED_IDLE
// thread; N: that CPU, kept awake; none: unpinned, nothing kept awake).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "host_rt.hpp"

int main(int argc, char** argv) {
  double seconds = 10.0;
  std::string cpu = "auto";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--cpu" && i + 1 < argc) cpu = argv[++i];
    else {
      std::fprintf(stderr, "usage: abs-wake-probe [--seconds 10] [--cpu auto|none|N]\n");
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }
  if (!(seconds > 0.0 && seconds <= 1200.0)) { std::fprintf(stderr, "abs-wake-probe: --seconds 0..1200\n"); return 2; }
  abs_host_rt::CpuKeeper keeper;
  int where = -1;
  if (cpu != "none") {
    char* end = nullptr;
    const long fixed = cpu == "auto" ? -1 : std::strtol(cpu.c_str(), &end, 10);
    if (cpu != "auto" && (*end != '\0' || fixed < 0)) { std::fprintf(stderr, "abs-wake-probe: --cpu auto|none|N\n"); return 2; }
    std::string msg;
    if (keeper.start(static_cast<int>(fixed), 300, &msg)) where = keeper.cpu();
    std::fprintf(stderr, "abs-wake-probe: %s\n", msg.c_str());
  }
  abs_host_rt::WakeProbe probe;
  std::string msg;
  if (!probe.start(where, 80, 1000u, &msg)) std::fprintf(stderr, "abs-wake-probe: %s\n", msg.c_str());
  const long ms = static_cast<long>(seconds * 1000.0);
  for (long t = 0; t < ms; t += 250) {
    struct timespec ts{0, 250000000L};
    nanosleep(&ts, nullptr);
    const std::string moved = keeper.watch();
    if (!moved.empty()) {
      std::fprintf(stderr, "abs-wake-probe: %s\n", moved.c_str());
      probe.move(keeper.cpu());
    }
  }
  const bool awake = keeper.keeping_awake();
  const abs_host_rt::ProbeResult r = probe.stop();
  keeper.stop();
  std::fputs(abs_host_rt::probe_json(r, keeper.cpu(), awake).c_str(), stdout);
  return 0;
}
