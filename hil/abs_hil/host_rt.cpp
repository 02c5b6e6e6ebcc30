#include "host_rt.hpp"

#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "abs_hil/json.hpp"

namespace abs_host_rt {

namespace {

int64_t mono_ns() {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

bool pin_thread(pthread_t th, int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<size_t>(cpu), &set);
  return pthread_setaffinity_np(th, sizeof set, &set) == 0;
}

int n_cpus() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

}  // namespace

std::vector<uint64_t> read_cpu_busy() {
  std::vector<uint64_t> busy;
  std::ifstream f("/proc/stat");
  std::string line;
  while (std::getline(f, line)) {
    if (line.compare(0, 3, "cpu") != 0 || line.size() < 4 || line[3] < '0' || line[3] > '9') continue;
    std::istringstream is(line);
    std::string name;
    uint64_t user = 0, nice = 0, sys = 0, idle = 0, iowait = 0, irq = 0, softirq = 0;
    is >> name >> user >> nice >> sys >> idle >> iowait >> irq >> softirq;
    const size_t k = static_cast<size_t>(std::atoi(name.c_str() + 3));
    if (busy.size() <= k) busy.resize(k + 1, 0);
    busy[k] = user + nice + sys + irq + softirq;
  }
  return busy;
}

uint64_t process_ticks(pid_t pid) {
  char path[64];
  std::snprintf(path, sizeof path, "/proc/%d/stat", static_cast<int>(pid));
  std::ifstream f(path);
  std::string s;
  if (!std::getline(f, s)) return 0;
  const size_t r = s.rfind(')');  // the command name may hold spaces
  if (r == std::string::npos) return 0;
  std::istringstream is(s.substr(r + 2));
  std::string field;
  uint64_t utime = 0, stime = 0;
  for (int i = 3; i <= 15 && is >> field; ++i) {
    if (i == 14) utime = std::strtoull(field.c_str(), nullptr, 10);
    if (i == 15) stime = std::strtoull(field.c_str(), nullptr, 10);
  }
  return utime + stime;
}

bool pin_process(pid_t pid, int cpu) {
  char path[64];
  std::snprintf(path, sizeof path, "/proc/%d/task", static_cast<int>(pid));
  DIR* d = opendir(path);
  if (!d) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<size_t>(cpu), &set);
  bool ok = true;
  while (struct dirent* e = readdir(d)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    ok = sched_setaffinity(static_cast<pid_t>(std::atoi(e->d_name)), sizeof set, &set) == 0 && ok;
  }
  closedir(d);
  return ok;
}

// --- CpuKeeper -------------------------------------------------------------

std::vector<double> CpuKeeper::foreign_load(double window_s) {
  const std::vector<uint64_t> busy = read_cpu_busy();
  uint64_t ours = process_ticks(getpid());
  for (pid_t p : pids_) ours += process_ticks(p);
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  std::vector<double> load(busy.size(), 0.0);
  for (size_t c = 0; c < busy.size() && c < last_busy_.size(); ++c) {
    double ticks = static_cast<double>(busy[c] - last_busy_[c]);
    // our own processes run on our CPU only: what is left there is someone else's
    if (static_cast<int>(c) == cpu_) ticks -= static_cast<double>(ours - last_ours_);
    load[c] = std::max(0.0, ticks / hz / window_s);
  }
  last_busy_ = busy;
  last_ours_ = ours;
  return load;
}

bool CpuKeeper::start(int fixed_cpu, int sample_ms, std::string* msg) {
  const int n = n_cpus();
  if (n < 2) {
    *msg = "one CPU only: no placement, no keep-awake thread";
    return false;
  }
  fixed_ = fixed_cpu >= 0;
  cpu_ = fixed_ ? fixed_cpu % n : n - 1;
  last_busy_ = read_cpu_busy();
  last_ours_ = process_ticks(getpid());
  last_ns_ = mono_ns();
  struct timespec ts{sample_ms / 1000, (sample_ms % 1000) * 1000000L};
  nanosleep(&ts, nullptr);
  const int64_t now = mono_ns();
  const std::vector<double> load = foreign_load(static_cast<double>(now - last_ns_) / 1e9);
  last_ns_ = now;
  int busiest = 0;
  for (int c = 1; c < static_cast<int>(load.size()); ++c)
    if (load[static_cast<size_t>(c)] > load[static_cast<size_t>(busiest)]) busiest = c;
  const bool loaded = !load.empty() && load[static_cast<size_t>(busiest)] >= 0.5;
  if (!fixed_ && loaded) cpu_ = busiest;
  awake_ = !loaded;
  spin_cpu_ = cpu_;
  spinner_ = std::thread(&CpuKeeper::spin, this);
  char b[256];
  std::snprintf(b, sizeof b, "real-time processes on CPU %d; %s", cpu_,
                loaded ? "another process keeps a CPU busy, so it stays awake without a keep-awake thread"
                       : "a SCHED_IDLE keep-awake thread keeps it from halting");
  if (loaded) {
    std::snprintf(b + std::strlen(b), sizeof b - std::strlen(b), " (load on CPU %d: %.0f %%)", busiest,
                  100.0 * load[static_cast<size_t>(busiest)]);
  }
  *msg = b;
  return true;
}

void CpuKeeper::spin() {
  struct sched_param sp;
  std::memset(&sp, 0, sizeof sp);
  pthread_setschedparam(pthread_self(), SCHED_IDLE, &sp);
  int pinned = -1;
  while (!quit_.load(std::memory_order_relaxed)) {
    const int want = spin_cpu_.load();
    if (want != pinned) {
      pin_thread(pthread_self(), want);
      pinned = want;
    }
    if (!awake_.load(std::memory_order_relaxed)) {
      struct timespec ts{0, 5000000L};
      nanosleep(&ts, nullptr);
      continue;
    }
    const int64_t until = mono_ns() + 2000000LL;  // spin 2 ms, then look at the flags again
    while (mono_ns() < until) {
    }
  }
}

std::string CpuKeeper::watch() {
  if (cpu_ < 0) return "";
  const int64_t now = mono_ns();
  const double window = static_cast<double>(now - last_ns_) / 1e9;
  if (window < 0.2) return "";
  last_ns_ = now;
  const std::vector<double> load = foreign_load(window);
  int busiest = cpu_;
  for (int c = 0; c < static_cast<int>(load.size()); ++c)
    if (load[static_cast<size_t>(c)] > load[static_cast<size_t>(busiest)] + 0.1) busiest = c;
  const bool loaded = busiest < static_cast<int>(load.size()) && load[static_cast<size_t>(busiest)] >= 0.5;
  char b[256] = "";
  // a move costs the processes a migration: only for a load seen in two
  // windows in a row (the guest scheduler moves busy threads back and forth)
  move_votes_ = (!fixed_ && loaded && busiest != cpu_) ? move_votes_ + 1 : 0;
  if (move_votes_ >= 2) {
    move_votes_ = 0;
    cpu_ = busiest;
    for (pid_t p : pids_) pin_process(p, cpu_);
    spin_cpu_ = cpu_;
    ++moves_;
    // the guest scheduler tends to move a busy process away from the CPU our
    // real-time processes share with it, and we follow: say so a few times only
    if (moves_ <= 3)
      std::snprintf(b, sizeof b, "another process keeps CPU %d busy (%.0f %%): real-time processes moved there%s", cpu_,
                    100.0 * load[static_cast<size_t>(busiest)], moves_ == 3 ? " (further moves not shown)" : "");
  }
  const bool want_awake = !loaded;
  awake_votes_ = want_awake != awake_.load() ? awake_votes_ + 1 : 0;
  if (awake_votes_ >= 2) {
    awake_votes_ = 0;
    awake_ = want_awake;
    if (!b[0])
      std::snprintf(b, sizeof b, "keep-awake thread on CPU %d %s", cpu_,
                    want_awake ? "on (no other load keeps it busy)" : "off (another process keeps it busy)");
  }
  return b;
}

void CpuKeeper::stop() {
  quit_ = true;
  if (spinner_.joinable()) spinner_.join();
}

// --- WakeProbe -------------------------------------------------------------

bool WakeProbe::start(int cpu, int prio, uint32_t period_us, std::string* msg) {
  cpu_ = cpu;
  prio_ = prio;
  period_us_ = period_us;
  res_.period_us = period_us;
  want_cpu_ = cpu;
  late_us_.reserve(1200000);  // 20 min of 1 ms periods: no allocation while it runs
  quit_ = false;
  th_ = std::thread(&WakeProbe::run, this);
  struct sched_param sp;
  std::memset(&sp, 0, sizeof sp);
  sp.sched_priority = prio;
  started_ = true;
  res_.sched_fifo = false;
  if (pthread_setschedparam(th_.native_handle(), SCHED_FIFO, &sp) != 0) {
    *msg = "the wake-up probe could not get SCHED_FIFO (not root?): its floor is not comparable";
    return false;
  }
  res_.sched_fifo = true;
  return true;
}

void WakeProbe::move(int cpu) { want_cpu_ = cpu; }

void WakeProbe::run() {
  const int64_t T = static_cast<int64_t>(period_us_) * 1000LL;
  // half a period off the plant's likely phase; the phase does not matter for the floor
  int64_t next = mono_ns() + 2 * T + T / 2;
  int pinned = -2;
  while (!quit_.load(std::memory_order_relaxed)) {
    const int want = want_cpu_.load();
    if (want != pinned) {
      if (want >= 0) pin_thread(pthread_self(), want);
      pinned = want;
    }
    struct timespec ts{static_cast<time_t>(next / 1000000000LL), static_cast<long>(next % 1000000000LL)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const int64_t late = mono_ns() - next;
    const double us = static_cast<double>(late) / 1000.0;
    ++res_.periods;
    if (us > 50.0) ++res_.late_50us;
    if (us > 100.0) ++res_.late_100us;
    if (late > T / 2) {
      ++res_.late_500us;
      res_.paused_ms += us / 1000.0;
    }
    res_.max_late_us = std::max(res_.max_late_us, us);
    if (late_us_.size() < late_us_.capacity()) late_us_.push_back(us);
    next += T;
    if (late > T) next += (late / T) * T;  // a stall: the next deadline after it, as a timer would
  }
}

ProbeResult WakeProbe::stop() {
  if (!started_) return res_;
  quit_ = true;
  if (th_.joinable()) th_.join();
  started_ = false;
  std::vector<double> v = late_us_;
  if (!v.empty()) {
    const size_t i = static_cast<size_t>(std::floor(0.99 * static_cast<double>(v.size() - 1)));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
    res_.p99_late_us = v[i];
  }
  return res_;
}

std::string probe_json(const ProbeResult& r, int cpu, bool keep_awake) {
  abs_hil::Json o;
  o["cpu"] = cpu;
  o["keep_awake"] = keep_awake;
  o["sched_fifo"] = r.sched_fifo;
  o["periods"] = r.periods;
  o["late_over_50us"] = r.late_50us;
  o["late_over_100us"] = r.late_100us;
  o["late_over_half_period"] = r.late_500us;
  o["miss_fraction"] = abs_hil::json_fixed(r.miss_fraction(), 6);
  o["wake_late_p99_us"] = abs_hil::json_fixed(r.p99_late_us, 2);
  o["wake_late_max_us"] = abs_hil::json_fixed(r.max_late_us, 2);
  o["paused_ms"] = abs_hil::json_fixed(r.paused_ms, 3);
  o["paused_fraction"] = abs_hil::json_fixed(
      r.periods ? r.paused_ms / (static_cast<double>(r.periods) * static_cast<double>(r.period_us) / 1000.0) : 0.0, 6);
  return abs_hil::json_text(o);
}

}  // namespace abs_host_rt
