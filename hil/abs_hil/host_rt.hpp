// Real time on a shared host (docs/performance.md "Real time on a shared host").
//
// Measured on the CI machine type (2 vCPUs of a hypervisor that grants the
// whole VM about 1.1 CPUs): a real-time thread that sleeps on a halted vCPU
// wakes more than 500 us late in 2-6 % of 1 ms periods; on a vCPU that never
// halts, in 0.1-0.3 %. Keeping both vCPUs busy exceeds the VM's CPU share and
// the hypervisor stops the whole VM for up to 30 ms. So:
//
//   CpuKeeper  pins abs-bcu and abs-plant to one CPU. When another process
//              already keeps a CPU busy, that is the CPU (the real-time
//              processes preempt it, and the VM's demand stays at one CPU);
//              otherwise a SCHED_IDLE keep-awake thread spins on the chosen
//              CPU so that it never halts (it yields to anything runnable).
//              Every 250 ms it looks again and follows a load that moved.
//   WakeProbe  a SCHED_FIFO thread on the same CPU that sleeps to 1 ms
//              absolute deadlines and counts how late it wakes: the platform's
//              floor, measured beside the run under the same conditions.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace abs_host_rt {

// Per-CPU busy time (user + nice + system + irq + softirq, not steal) in ticks.
std::vector<uint64_t> read_cpu_busy();
// utime + stime of a process (all its threads), in ticks; 0 if it is gone.
uint64_t process_ticks(pid_t pid);
// Pins every thread of pid to cpu; false if any refused.
bool pin_process(pid_t pid, int cpu);

class CpuKeeper {
 public:
  ~CpuKeeper() { stop(); }
  // Samples the CPUs for sample_ms, picks the CPU and starts the keep-awake
  // thread if no other process keeps a CPU busy. fixed_cpu >= 0: that CPU.
  // Returns false (and says why in msg) when there is only one CPU.
  bool start(int fixed_cpu, int sample_ms, std::string* msg);
  int cpu() const { return cpu_; }
  bool keeping_awake() const { return awake_.load(); }
  // The processes to keep on the CPU (pinned again when it moves).
  void add(pid_t pid) { pids_.push_back(pid); }
  // Call every ~250 ms: measures the other processes' load again and follows
  // it; returns a line to print when the placement changed (else empty).
  std::string watch();
  void stop();
  int moves() const { return moves_; }

 private:
  void spin();
  std::vector<double> foreign_load(double window_s);
  int cpu_ = -1;
  bool fixed_ = false;
  std::atomic<bool> awake_{false};
  std::atomic<bool> quit_{false};
  std::atomic<int> spin_cpu_{-1};
  std::thread spinner_;
  std::vector<pid_t> pids_;
  std::vector<uint64_t> last_busy_;
  uint64_t last_ours_ = 0;
  int64_t last_ns_ = 0;
  int moves_ = 0;
  int move_votes_ = 0, awake_votes_ = 0;
};

struct ProbeResult {
  uint64_t periods = 0;
  uint64_t late_50us = 0, late_100us = 0, late_500us = 0;  // wake-ups later than
  double max_late_us = 0.0;
  double p99_late_us = 0.0;
  double paused_ms = 0.0;  // the lateness of the wake-ups later than T/2, summed (a stall counts whole)
  // the probe ran at SCHED_FIFO: without it, its floor is not comparable with the run's
  // (the run outranks it) and excuses nothing (docs/hil.md "Timing verdict")
  bool sched_fifo = false;
  uint32_t period_us = 1000;
  double miss_fraction() const { return periods ? static_cast<double>(late_500us) / static_cast<double>(periods) : 0.0; }
};

class WakeProbe {
 public:
  ~WakeProbe() { stop(); }
  // SCHED_FIFO priority prio (below the HIL processes' 80), pinned to cpu
  // (-1: not pinned), period_us deadlines. Returns false with a message when
  // the real-time priority is refused (the floor is then not comparable).
  bool start(int cpu, int prio, uint32_t period_us, std::string* msg);
  void move(int cpu);
  ProbeResult stop();

 private:
  void run();
  int cpu_ = -1, prio_ = 70;
  uint32_t period_us_ = 1000;
  std::atomic<bool> quit_{false};
  std::atomic<int> want_cpu_{-1};
  std::thread th_;
  std::vector<double> late_us_;
  ProbeResult res_;
  bool started_ = false;
};

std::string probe_json(const ProbeResult& r, int cpu, bool keep_awake);

}  // namespace abs_host_rt
