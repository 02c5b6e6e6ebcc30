// abs-hil: the HIL harness. Starts abs-bcu and abs-plant on one bus (SocketCAN
// or LCM), in lockstep or real time, shows progress, collects the record,
// prints the score table, writes DIR/record.json, DIR/trace.csv and the plots,
// and stops both processes cleanly on success, on Ctrl-C and when either dies.
//
// For LCM over udpm both processes run inside a private network namespace
// (CLONE_NEWNET as root, CLONE_NEWUSER|CLONE_NEWNET otherwise: what `unshare -n`
// and `unshare -rn` do) with lo up, multicast on and 224.0.0.0/4 routed to lo,
// so no traffic reaches a real interface and parallel runs cannot hear each other.
//
// Exit status: 0 the aircraft stopped, 1 it did not, 2 bad options, 3 the run
// failed (a process died, no record), 6 (real time) the BCU's own figures
// failed their limits (DIR/bcu_own.json, docs/hil.md "The BCU's own figures"),
// 130 interrupted.
#include <sched.h>
#include <signal.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "abs_hil/bcu_own_timing.hpp"
#include "abs_hil/json.hpp"
#include "host_rt.hpp"

#ifndef ABS_BCU_PATH
#define ABS_BCU_PATH "abs-bcu"
#endif
#ifndef ABS_PLANT_PATH
#define ABS_PLANT_PATH "abs-plant"
#endif
#ifndef ABS_SOURCE_DIR
#define ABS_SOURCE_DIR "."
#endif
#ifndef ABS_PYTHON
#define ABS_PYTHON "python3"
#endif

namespace {

const char* kProg = "abs-hil";

int usage() {
  std::fprintf(stderr,
               "usage: abs-hil run SCENARIO.toml --transport lcm|socketcan --mode lockstep|realtime\n"
               "                   [--iface vcan0] --out DIR [--algorithm NAME] [--lcm-url URL]\n"
               "                   [--timeout-ms N] [--trace-every N] [--lcm-log FILE] [--no-plots] [--no-netns] [--quiet]\n"
               "                   [--cpu auto|none|N] [--no-probe] [--bcu-opt ARG]... [--plant-opt ARG]...\n"
               "  --cpu (real time): auto (default) pins both processes to one CPU, the one another process\n"
               "  keeps busy if any, else kept from halting by a SCHED_IDLE thread (docs/performance.md);\n"
               "  N: that CPU; none: not pinned. A wake-up probe beside the run writes DIR/floor.json.\n"
               "  --bcu-opt/--plant-opt ARG: pass ARG on to abs-bcu/abs-plant (e.g. --bcu-opt --cpu --bcu-opt -1)\n"
               "  --lcm-log FILE: also run lcm-logger (inside the namespace) recording every channel to FILE\n"
               "  lcm over udpm runs inside a private network namespace (no traffic leaves it);\n"
               "  --no-netns uses the current namespace (needs a multicast route; never on a real network).\n");
  return 2;
}

std::string describe(int status) {
  char buf[96];
  if (WIFEXITED(status)) std::snprintf(buf, sizeof buf, "exit status %d", WEXITSTATUS(status));
  else if (WIFSIGNALED(status)) std::snprintf(buf, sizeof buf, "killed by signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
  else std::snprintf(buf, sizeof buf, "status 0x%x", status);
  return buf;
}

bool write_file(const char* path, const std::string& s) {
  std::ofstream o(path);
  if (!o) return false;
  o << s;
  return static_cast<bool>(o);
}

// Runs a helper command (ip) and waits; true on exit 0.
bool run_cmd(const std::vector<std::string>& args, std::string* why) {
  pid_t pid = fork();
  if (pid < 0) { *why = std::string("fork: ") + std::strerror(errno); return false; }
  if (pid == 0) {
    std::vector<char*> av;
    for (const auto& a : args) av.push_back(const_cast<char*>(a.c_str()));
    av.push_back(nullptr);
    execvp(av[0], av.data());
    std::fprintf(stderr, "%s: cannot run %s: %s\n", kProg, av[0], std::strerror(errno));
    _exit(127);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
  if (!(WIFEXITED(st) && WEXITSTATUS(st) == 0)) {
    std::string cmd;
    for (const auto& a : args) cmd += (cmd.empty() ? "" : " ") + a;
    *why = "'" + cmd + "' failed (" + describe(st) + ")";
    return false;
  }
  return true;
}

// Private network namespace with a loopback multicast route.
bool enter_private_netns(std::string* why) {
  const uid_t uid = geteuid();
  const gid_t gid = getegid();
  if (uid == 0) {
    if (unshare(CLONE_NEWNET) != 0) { *why = std::string("unshare(CLONE_NEWNET): ") + std::strerror(errno); return false; }
  } else {
    if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) {
      *why = std::string("unshare(CLONE_NEWUSER|CLONE_NEWNET): ") + std::strerror(errno) +
             " (unprivileged user namespaces disabled? run as root)";
      return false;
    }
    char map[64];
    std::snprintf(map, sizeof map, "0 %u 1\n", static_cast<unsigned>(uid));
    bool ok = write_file("/proc/self/setgroups", "deny\n") && write_file("/proc/self/uid_map", map);
    std::snprintf(map, sizeof map, "0 %u 1\n", static_cast<unsigned>(gid));
    ok = ok && write_file("/proc/self/gid_map", map);
    if (!ok) { *why = "cannot write the user namespace id maps"; return false; }
  }
  return run_cmd({"ip", "link", "set", "lo", "up"}, why) && run_cmd({"ip", "link", "set", "lo", "multicast", "on"}, why) &&
         run_cmd({"ip", "route", "add", "224.0.0.0/4", "dev", "lo"}, why);
}

struct Child {
  const char* name;
  pid_t pid = -1;
  bool running = false;
  int status = 0;
};

pid_t spawn(Child& c, const std::vector<std::string>& args, pid_t pgid, const sigset_t& oldmask, int err_fd,
            bool silence_stdout = false) {
  const pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) {
    std::fprintf(stderr, "%s: fork: %s\n", kProg, std::strerror(errno));
    return -1;
  }
  if (pid == 0) {
    setpgid(0, pgid);  // one process group for both: the harness signals it as a whole
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // the harness dying takes the children with it
    if (getppid() != parent) _exit(1);
    sigprocmask(SIG_SETMASK, &oldmask, nullptr);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    if (err_fd >= 0) dup2(err_fd, STDERR_FILENO);
    if (silence_stdout) {
      FILE* devnull = std::fopen("/dev/null", "w");
      if (devnull) dup2(fileno(devnull), STDOUT_FILENO);
    }
    std::vector<char*> av;
    for (const auto& a : args) av.push_back(const_cast<char*>(a.c_str()));
    av.push_back(nullptr);
    execv(av[0], av.data());
    std::fprintf(stderr, "%s: cannot start %s (%s): %s\n", kProg, c.name, av[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pgid == 0 ? pid : pgid);
  c.pid = pid;
  c.running = true;
  return pid;
}

void reap(Child& c) {
  if (!c.running) return;
  int st = 0;
  pid_t r = waitpid(c.pid, &st, WNOHANG);
  if (r == c.pid) { c.running = false; c.status = st; }
}

// SIGTERM to the whole group, 2 s grace, then SIGKILL; every child reaped.
void stop_group(pid_t pgid, const std::vector<Child*>& kids) {
  if (pgid <= 0) return;
  auto any_running = [&]() {
    bool r = false;
    for (Child* c : kids) { reap(*c); r = r || c->running; }
    return r;
  };
  kill(-pgid, SIGTERM);
  for (int i = 0; i < 40 && any_running(); ++i) {
    struct timespec ts{0, 50000000L};
    nanosleep(&ts, nullptr);
  }
  kill(-pgid, SIGKILL);  // also takes strays of the group
  for (Child* c : kids) {
    if (c->running) {
      int st = 0;
      while (waitpid(c->pid, &st, 0) < 0 && errno == EINTR) {}
      c->running = false;
      c->status = st;
    }
  }
}

// The BCU's own figures (abs-bcu --self-timing) judged, printed, and put in the record's and
// timing.json's "timing" as "bcu_own". Returns 0 when they hold, 6 when they do not, 3 when
// abs-bcu wrote none or the record cannot be rewritten.
int judge_bcu_own_figures(const std::string& out) {
  const std::string path = out + "/bcu_own.json";
  abs_hil::BcuOwnTiming t;
  std::string err;
  try {
    std::ifstream f(path);
    if (!f) throw std::runtime_error("missing");
    const abs_hil::Json j = abs_hil::Json::parse(f);
    if (!abs_hil::bcu_own_from_json(j, &t, &err)) throw std::runtime_error(err);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: abs-bcu left no figures of its own in %s (%s)\n", kProg, path.c_str(), e.what());
    return 3;
  }
  abs_hil::judge_bcu_own(t);
  std::fputs(abs_hil::bcu_own_line(t).c_str(), stdout);
  const abs_hil::Json own = abs_hil::bcu_own_json(t);
  for (const char* name : {"/record.json", "/timing.json"}) {
    const std::string file = out + name;
    try {
      std::ifstream f(file);
      abs_hil::Json j = abs_hil::Json::parse(f);
      j["timing"]["bcu_own"] = own;
      f.close();
      if (!write_file(file.c_str(), abs_hil::json_text(j))) throw std::runtime_error("cannot write");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: error: cannot add the BCU's own figures to %s (%s)\n", kProg, file.c_str(), e.what());
      return 3;
    }
  }
  return t.valid ? 0 : 6;
}

bool file_exists(const std::string& p) {
  struct stat sb;
  return stat(p.c_str(), &sb) == 0;
}

// The processes' messages and the plant's progress on one terminal: on a TTY
// the progress is one updating line and every message gets a line of its own
// above it; piped, everything is plain lines.
class Console {
 public:
  Console() : tty_(isatty(STDERR_FILENO) != 0) {}
  void feed(const char* data, size_t n) {
    buf_.append(data, n);
    size_t nl;
    while ((nl = buf_.find('\n')) != std::string::npos) {
      line(buf_.substr(0, nl));
      buf_.erase(0, nl + 1);
    }
  }
  void line(const std::string& l) {
    if (l.rfind("progress ", 0) == 0) {
      progress_ = "  " + l.substr(9);
      if (tty_) std::fprintf(stderr, "\r\033[K%s", progress_.c_str());
      else std::fprintf(stderr, "%s\n", progress_.c_str());
      return;
    }
    if (tty_ && !progress_.empty()) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s\n", l.c_str());
    if (tty_ && !progress_.empty()) std::fprintf(stderr, "%s", progress_.c_str());
  }
  void finish() {
    if (!buf_.empty()) line(buf_);
    buf_.clear();
    if (tty_ && !progress_.empty()) std::fprintf(stderr, "\n");
    progress_.clear();
  }

 private:
  bool tty_;
  std::string buf_, progress_;
};

// Everything the children wrote so far (non-blocking read end).
void drain_pipe(int fd, Console& con) {
  char b[4096];
  ssize_t n;
  while ((n = read(fd, b, sizeof b)) > 0) con.feed(b, static_cast<size_t>(n));
}

// The command line of "abs-hil run".
struct HilOptions {
  std::string scenario, transport = "lcm", mode = "realtime", iface = "vcan0", out, algorithm;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0", timeout_ms, trace_every, lcm_log;
  bool plots = true, netns = true, quiet = false, probe_on = true;
  std::string cpu_opt = "auto";
  int fixed_cpu = -1;  // --cpu N
  std::vector<std::string> bcu_extra, plant_extra;
};

// Parses and checks the options and creates the output directory; returns -1 when
// the run may go on, else the exit status.
int parse_hil_args(int argc, char** argv, HilOptions& o) {
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "%s: %s needs a value\n", kProg, a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (a == "--transport") o.transport = value();
    else if (a == "--mode") o.mode = value();
    else if (a == "--iface") o.iface = value();
    else if (a == "--out") o.out = value();
    else if (a == "--algorithm") o.algorithm = value();
    else if (a == "--lcm-url") o.lcm_url = value();
    else if (a == "--timeout-ms") o.timeout_ms = value();
    else if (a == "--trace-every") o.trace_every = value();
    else if (a == "--lcm-log") o.lcm_log = value();
    else if (a == "--no-plots") o.plots = false;
    else if (a == "--no-netns") o.netns = false;
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--cpu") o.cpu_opt = value();
    else if (a == "--no-probe") o.probe_on = false;
    else if (a == "--bcu-opt") o.bcu_extra.push_back(value());
    else if (a == "--plant-opt") o.plant_extra.push_back(value());
    else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "%s: unknown option %s\n", kProg, a.c_str()); return usage(); }
    else if (o.scenario.empty()) o.scenario = a;
    else return usage();
  }
  if (o.scenario.empty() || o.out.empty()) return usage();
  if (o.transport != "lcm" && o.transport != "socketcan") { std::fprintf(stderr, "%s: --transport lcm|socketcan\n", kProg); return 2; }
  if (o.mode != "lockstep" && o.mode != "realtime") { std::fprintf(stderr, "%s: --mode lockstep|realtime\n", kProg); return 2; }
  if (o.cpu_opt != "auto" && o.cpu_opt != "none") {
    char* end = nullptr;
    const long c = std::strtol(o.cpu_opt.c_str(), &end, 10);
    if (o.cpu_opt.empty() || *end != '\0' || c < 0 || c > 1023) {
      std::fprintf(stderr, "%s: --cpu auto|none|N, got '%s'\n", kProg, o.cpu_opt.c_str());
      return 2;
    }
    o.fixed_cpu = static_cast<int>(c);
  }
  if (!file_exists(o.scenario)) { std::fprintf(stderr, "%s: no scenario file %s\n", kProg, o.scenario.c_str()); return 2; }
  if (!run_cmd({"mkdir", "-p", o.out}, &o.algorithm) && !file_exists(o.out)) {
    std::fprintf(stderr, "%s: cannot create %s\n", kProg, o.out.c_str());
    return 2;
  }
  return -1;
}

// What both processes take: the bus and the algorithm.
std::vector<std::string> common_args(const HilOptions& o) {
  std::vector<std::string> common = {"--transport", o.transport, "--mode", o.mode};
  if (o.transport == "socketcan") { common.push_back("--iface"); common.push_back(o.iface); }
  else { common.push_back("--lcm-url"); common.push_back(o.lcm_url); }
  if (!o.algorithm.empty()) { common.push_back("--algorithm"); common.push_back(o.algorithm); }
  return common;
}

// The BCU is given its parameter file, never the scenario (docs/bcu-params.md):
// abs-plant writes the scenario's to path. False after saying why.
bool write_bcu_params(const HilOptions& o, const std::string& path) {
  std::vector<std::string> write = {ABS_PLANT_PATH, o.scenario, "--write-bcu-params", path};
  if (!o.algorithm.empty()) { write.push_back("--algorithm"); write.push_back(o.algorithm); }
  std::string why;
  if (run_cmd(write, &why)) return true;
  std::fprintf(stderr, "%s: the scenario gives no BCU parameter set: %s\n", kProg, why.c_str());
  return false;
}

// The pipe the children's stderr comes through to the harness (Console); false after
// saying why when it cannot be made.
bool error_pipe(int errp[2]) {
  if (pipe2(errp, O_CLOEXEC) != 0) { std::fprintf(stderr, "%s: pipe: %s\n", kProg, std::strerror(errno)); return false; }
  fcntl(errp[0], F_SETFL, O_NONBLOCK);
  // a full pipe must never block a real-time process: it loses the line instead
  fcntl(errp[1], F_SETFL, O_NONBLOCK);
  fcntl(errp[1], F_SETPIPE_SZ, 1 << 20);
  return true;
}

// The two processes' command lines: what both take (common), then each one's own.
void child_args(const HilOptions& o, const std::vector<std::string>& common, const std::string& own_file,
                const std::string& bcu_params, std::vector<std::string>& bcu_args,
                std::vector<std::string>& plant_args) {
  bcu_args = {ABS_BCU_PATH, bcu_params};
  bcu_args.insert(bcu_args.end(), common.begin(), common.end());
  if (o.mode == "realtime") { bcu_args.push_back("--self-timing"); bcu_args.push_back(own_file); }
  bcu_args.insert(bcu_args.end(), o.bcu_extra.begin(), o.bcu_extra.end());
  plant_args = {ABS_PLANT_PATH, o.scenario};
  plant_args.insert(plant_args.end(), common.begin(), common.end());
  for (const char* opt : {"--json", "record.json", "--trace", "trace.csv", "--summary", "summary.txt", "--timing", "timing.json"}) {
    std::string s = opt;
    plant_args.push_back(s[0] == '-' ? s : o.out + "/" + s);
  }
  if (!o.timeout_ms.empty()) { plant_args.push_back("--timeout-ms"); plant_args.push_back(o.timeout_ms); }
  if (!o.trace_every.empty()) { plant_args.push_back("--trace-every"); plant_args.push_back(o.trace_every); }
  if (!o.quiet) plant_args.push_back("--progress");
  plant_args.insert(plant_args.end(), o.plant_extra.begin(), o.plant_extra.end());
}

// Watches the run until the plant ends it, a process dies or a signal comes: the
// exit status so far (0 or 1 from the plant, 3 a process failed, 130 interrupted),
// with what went wrong in error.
int supervise(Child& bcu, Child& plant, abs_host_rt::CpuKeeper& keeper, abs_host_rt::WakeProbe& probe, bool place,
              int sfd, int err_fd, Console& con, std::string& error) {
  for (;;) {
    if (place) {
      const std::string moved = keeper.watch();
      if (!moved.empty()) {
        con.line(std::string(kProg) + ": " + moved);
        probe.move(keeper.cpu());
      }
    }
    reap(bcu);
    reap(plant);
    if (!plant.running) {
      if (WIFEXITED(plant.status) && (WEXITSTATUS(plant.status) == 0 || WEXITSTATUS(plant.status) == 1)) {
        return WEXITSTATUS(plant.status);
      }
      error = "abs-plant (pid " + std::to_string(plant.pid) + ") ended the run: " + describe(plant.status) +
              (bcu.running ? "; stopping abs-bcu" : "");
      return 3;
    }
    if (!bcu.running) {
      error = "abs-bcu (pid " + std::to_string(bcu.pid) + ") died during the run: " + describe(bcu.status) +
              "; stopping abs-plant";
      return 3;
    }
    struct pollfd pf[2] = {{sfd, POLLIN, 0}, {err_fd, POLLIN, 0}};
    poll(pf, 2, 200);
    drain_pipe(err_fd, con);
    struct signalfd_siginfo si;
    int sig = 0;
    while (read(sfd, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
      if (si.ssi_signo != SIGCHLD) sig = static_cast<int>(si.ssi_signo);
    }
    if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP) {
      error = std::string("interrupted (") + strsignal(sig) + "): stopping abs-bcu and abs-plant";
      return 130;
    }
  }
}

// The plant's summary, the platform's floor and the placement on stdout; false
// when the plant wrote no record.
bool print_report(const HilOptions& o, bool probing, const abs_host_rt::ProbeResult& floor,
                  const abs_host_rt::CpuKeeper& keeper) {
  std::ifstream sf(o.out + "/summary.txt");
  std::stringstream ss;
  ss << sf.rdbuf();
  if (ss.str().empty()) { std::fprintf(stderr, "%s: error: abs-plant wrote no record\n", kProg); return false; }
  std::fputs(ss.str().c_str(), stdout);
  if (probing && floor.periods > 0) {
    std::printf("  platform floor: a bare %s thread %s on CPU %d woke more than 500 us late in "
                "%" PRIu64 " of %" PRIu64 " periods (%.2f %%), p99 %.0f us, max %.1f ms%s\n",
                floor.sched_fifo ? "SCHED_FIFO" : "SCHED_OTHER", floor.sched_fifo ? "above the run" : "below the run",
                keeper.cpu(), floor.late_500us, floor.periods, 100.0 * floor.miss_fraction(), floor.p99_late_us,
                floor.max_late_us / 1000.0, floor.sched_fifo ? "" : " (NOT COMPARABLE: no SCHED_FIFO; it excuses nothing)");
    if (keeper.moves() > 0)
      std::printf("  placement: the real-time processes followed another process's load %d times\n", keeper.moves());
  }
  return true;
}

// The plots of the run (abs-plots: abs_tools.plots, hil/python/abs_tools), with the signals unblocked for it.
void run_plots(const HilOptions& o, const sigset_t& oldmask) {
  const std::string script = std::string(ABS_SOURCE_DIR) + "/hil/python/abs_tools/abs_tools/plots.py";
  if (!file_exists(script)) {
    std::fprintf(stderr, "%s: %s not found: no plots (record and trace are written)\n", kProg, script.c_str());
  } else {
    std::string why;
    sigprocmask(SIG_SETMASK, &oldmask, nullptr);
    if (!run_cmd({ABS_PYTHON, "-m", "abs_tools.plots", "--trace", o.out + "/trace.csv", "--record", o.out + "/record.json", "--out", o.out}, &why))
      std::fprintf(stderr, "%s: warning: plots failed: %s\n", kProg, why.c_str());
  }
}

// Starts the logger (with --lcm-log), abs-bcu and abs-plant in one process group;
// returns the group, or -1 when one cannot start (the others stopped).
pid_t start_children(const HilOptions& o, const std::vector<std::string>& bcu_args,
                     const std::vector<std::string>& plant_args, const sigset_t& oldmask, int err_fd, Child& bcu,
                     Child& plant, Child& logger) {
  pid_t pgid = 0;
  if (!o.lcm_log.empty() && o.transport == "lcm") {
    // logger first, so that it hears the run from its first frame
    pgid = spawn(logger, {"/usr/bin/lcm-logger", "-f", "--lcm-url=" + o.lcm_url, o.lcm_log}, 0, oldmask, err_fd, true);
    if (pgid < 0) return -1;
    struct timespec ts{0, 300000000L};
    nanosleep(&ts, nullptr);
  }
  {
    pid_t p = spawn(bcu, bcu_args, pgid, oldmask, err_fd);
    if (p < 0) { if (pgid > 0) kill(-pgid, SIGKILL); return -1; }
    if (pgid == 0) pgid = p;
  }
  if (spawn(plant, plant_args, pgid, oldmask, err_fd) < 0) { stop_group(pgid, {&bcu, &logger}); return -1; }
  return pgid;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") return usage();
  if (std::string(argv[1]) != "run") { std::fprintf(stderr, "%s: unknown command '%s'\n", kProg, argv[1]); return usage(); }
  HilOptions o;
  if (const int parsed = parse_hil_args(argc, argv, o); parsed >= 0) return parsed;

  const bool udpm = o.transport == "lcm" && o.lcm_url.rfind("udpm://", 0) == 0;
  if (udpm && o.netns) {
    std::string why;
    if (!enter_private_netns(&why)) {
      std::fprintf(stderr, "%s: cannot set up the private network namespace for LCM udpm: %s\n", kProg, why.c_str());
      return 3;
    }
  }

  std::vector<std::string> common = common_args(o);
  const std::string own_file = o.out + "/bcu_own.json";
  std::remove(own_file.c_str());
  const std::string bcu_params = o.out + "/bcu_params.toml";
  if (!write_bcu_params(o, bcu_params)) return 2;

  sigset_t set, oldmask;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) sigaddset(&set, s);
  // blocked before any thread starts: they inherit the mask, and the signals
  // reach the harness through its signalfd
  sigprocmask(SIG_BLOCK, &set, &oldmask);
  // real time on a shared host: one CPU for both processes, kept awake (host_rt.hpp)
  abs_host_rt::CpuKeeper keeper;
  const bool place = o.mode == "realtime" && o.cpu_opt != "none";
  if (place) {
    std::string msg;
    if (keeper.start(o.fixed_cpu, 300, &msg)) {
      common.push_back("--cpu");
      common.push_back(std::to_string(keeper.cpu()));
    }
    std::fprintf(stderr, "%s: %s\n", kProg, msg.c_str());
  }

  std::vector<std::string> bcu_args, plant_args;
  child_args(o, common, own_file, bcu_params, bcu_args, plant_args);
  std::remove((o.out + "/record.json").c_str());
  std::remove((o.out + "/summary.txt").c_str());

  int errp[2];
  if (!error_pipe(errp)) return 3;
  Console con;
  const int sfd = signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
  if (sfd < 0) { std::fprintf(stderr, "%s: signalfd: %s\n", kProg, std::strerror(errno)); return 3; }

  Child bcu{"abs-bcu"}, plant{"abs-plant"}, logger{"lcm-logger"};
  const pid_t pgid = start_children(o, bcu_args, plant_args, oldmask, errp[1], bcu, plant, logger);
  if (pgid < 0) return 3;
  close(errp[1]);  // the children hold the write end: EOF once they are gone
  std::fprintf(stderr, "%s: %s over %s%s: abs-bcu pid %d, abs-plant pid %d (process group %d)\n", kProg,
               o.mode.c_str(), o.transport.c_str(), udpm && o.netns ? " in a private network namespace" : "",
               static_cast<int>(bcu.pid), static_cast<int>(plant.pid), static_cast<int>(pgid));

  keeper.add(bcu.pid);
  keeper.add(plant.pid);
  abs_host_rt::WakeProbe probe;
  const bool probing = o.mode == "realtime" && o.probe_on;
  if (probing) {
    std::string msg;
    // priority 90, above the plant (81) and the BCU (80): the run can never
    // delay it, so its lateness is the platform's alone, and a run that loses
    // more periods than it did lost them itself (docs/hil.md "Timing verdict")
    if (!probe.start(keeper.cpu(), 90, 1000u, &msg)) std::fprintf(stderr, "%s: %s\n", kProg, msg.c_str());
  }

  std::string error;
  int rc = supervise(bcu, plant, keeper, probe, place, sfd, errp[0], con, error);
  const bool was_awake = keeper.keeping_awake();
  keeper.stop();
  const abs_host_rt::ProbeResult floor = probing ? probe.stop() : abs_host_rt::ProbeResult{};
  stop_group(pgid, {&bcu, &plant, &logger});
  // what the children wrote until they ended (every writer is gone now)
  drain_pipe(errp[0], con);
  con.finish();
  close(errp[0]);
  close(sfd);
  if (!error.empty()) std::fprintf(stderr, "%s: error: %s\n", kProg, error.c_str());
  if (probing && floor.periods > 0) write_file((o.out + "/floor.json").c_str(),
                                               abs_host_rt::probe_json(floor, keeper.cpu(), was_awake));
  if (rc != 0 && rc != 1) {
    std::fprintf(stderr, "%s: run failed; both processes stopped\n", kProg);
    return rc;
  }
  if (!print_report(o, probing, floor, keeper)) return 3;
  if (o.mode == "realtime") {
    const int own_rc = judge_bcu_own_figures(o.out);
    if (own_rc == 3) return 3;
    if (own_rc != 0) rc = own_rc;
  }
  std::fflush(stdout);
  if (o.plots) run_plots(o, oldmask);
  std::fprintf(stderr, "%s: report in %s (record.json, summary.txt, trace.csv, timing.json%s)\n", kProg, o.out.c_str(),
               o.plots ? ", plots" : "");
  return rc;
}
