// Shared by abs-bcu and abs-plant: the command line (CLI11) and its bus
// options, signal handling, opening the transport with a clear message.
#pragma once

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

extern "C" {
#include "hal_linux/can_transport.h"
#include "hal_common/hil_frames.h"
}

namespace abs_proc {

inline volatile int g_stop = 0;
inline volatile int g_stop_signal = 0;

inline void on_signal(int sig) {
  g_stop = 1;
  g_stop_signal = sig;
}

// SIGINT/SIGTERM set g_stop; no SA_RESTART so blocking waits return early.
inline void install_signals() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

struct BusOptions {
  std::string transport = "lcm";
  std::string iface = "vcan0";
  std::string lcm_url = ABS_LCM_DEFAULT_URL;
  std::string channel = ABS_LCM_DEFAULT_CHANNEL;
  std::string mode = "lockstep";
  bool lockstep() const { return mode == "lockstep"; }
};

// A command line as the processes had it before CLI11: an option given twice
// keeps its last value.
inline void keep_last_value(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

// The bus options both processes take (--transport --iface --lcm-url --channel --mode).
inline void add_bus_options(CLI::App& app, BusOptions& o) {
  app.add_option("--transport", o.transport);
  app.add_option("--iface", o.iface);
  app.add_option("--lcm-url", o.lcm_url);
  app.add_option("--channel", o.channel);
  app.add_option("--mode", o.mode);
}

// Parses a process's command line with CLI11: -1 to go on, else the exit
// status. -h/--help prints the process's usage (exit 0); anything refused
// (an unknown option, a missing or malformed value, an extra argument) prints
// "prog: why" and the usage (exit 2).
inline int parse_command_line(CLI::App& app, int argc, char** argv, const char* prog, int (*usage)()) {
  bool help = false;
  app.set_help_flag();  // the process's own usage text, not CLI11's
  app.add_flag("-h,--help", help);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n", prog, e.what());
    return usage();
  }
  if (help) {
    usage();
    return 0;
  }
  return -1;
}

inline bool check_bus_options(const char* prog, const BusOptions& o) {
  abs_can_transport_kind_t k;
  if (!abs_can_transport_kind_from_name(o.transport.c_str(), &k)) {
    std::fprintf(stderr, "%s: --transport must be lcm, socketcan or slcan, got '%s'\n", prog, o.transport.c_str());
    return false;
  }
  if (o.mode != "lockstep" && o.mode != "realtime") {
    std::fprintf(stderr, "%s: --mode must be lockstep or realtime, got '%s'\n", prog, o.mode.c_str());
    return false;
  }
  return true;
}

// Opens the transport in place (t must not move afterwards). Exits with a
// clear message on failure.
inline void open_transport(const char* prog, const BusOptions& o, const std::vector<uint32_t>& rx_ids,
                           abs_can_transport_t* t) {
  abs_can_transport_config_t cfg;
  std::memset(&cfg, 0, sizeof cfg);
  abs_can_transport_kind_from_name(o.transport.c_str(), &cfg.kind);
  cfg.iface = o.iface.c_str();
  cfg.lcm_url = o.lcm_url.c_str();
  cfg.lcm_channel = o.channel.c_str();
  for (uint32_t id : rx_ids) cfg.rx_ids[cfg.n_rx_ids++] = id;
  char err[512];
  if (!abs_can_transport_open(t, &cfg, err, sizeof err)) {
    std::fprintf(stderr, "%s: %s\n", prog, err);
    std::exit(3);
  }
}

}  // namespace abs_proc
