// In-process checks of the pieces behind the PIL link and the free-running
// plant: the SLCAN transport against a Unix socket the test serves, and the
// free-running timing verdict (rt_timing.cpp).
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <algorithm>

#include "abs_hil/rt_timing.hpp"

extern "C" {
#include "hal_linux/can_transport.h"
#include "hal_linux/hal_linux.h"
#include "hal_common/hil_frames.h"
}

namespace {

struct Server {
  std::string path;
  int lfd = -1, cfd = -1;
  Server() {
    char tmpl[] = "/tmp/abs-slcan-XXXXXX";
    const char* d = mkdtemp(tmpl);
    path = std::string(d ? d : "/tmp") + "/s.sock";
    lfd = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    EXPECT_EQ(bind(lfd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    EXPECT_EQ(listen(lfd, 1), 0);
  }
  ~Server() {
    if (cfd >= 0) close(cfd);
    if (lfd >= 0) close(lfd);
    unlink(path.c_str());
    rmdir(path.substr(0, path.rfind('/')).c_str());
  }
  void accept_one() { cfd = accept(lfd, nullptr, nullptr); ASSERT_GE(cfd, 0); }
  void put(const std::string& s) { ASSERT_EQ(write(cfd, s.data(), s.size()), static_cast<ssize_t>(s.size())); }
  std::string get(size_t n) {
    std::string s;
    while (s.size() < n) {
      char b[256];
      ssize_t r = read(cfd, b, std::min(sizeof b, n - s.size()));
      if (r <= 0) break;
      s.append(b, static_cast<size_t>(r));
    }
    return s;
  }
};

bool receive_within(abs_can_transport_t* t, abs_can_frame_t* f, int tries = 100) {
  for (int i = 0; i < tries; ++i) {
    if (abs_can_transport_receive(t, f) == HAL_CAN_OK) return true;
    abs_can_transport_wait(t, abs_monotonic_ns() + 10000000LL);
  }
  return false;
}

}  // namespace

TEST(Slcan, FramesBothWaysFilterAndMalformedLines) {
  Server srv;
  abs_can_transport_config_t cfg{};
  cfg.kind = ABS_CAN_TRANSPORT_SLCAN;
  const std::string iface = "unix:" + srv.path;
  cfg.iface = iface.c_str();
  cfg.rx_ids[0] = 0x0A0;
  cfg.rx_ids[1] = ABS_ID_HIL_ACK;
  cfg.n_rx_ids = 2;
  abs_can_transport_t t;
  char err[256] = "";
  ASSERT_TRUE(abs_can_transport_open(&t, &cfg, err, sizeof err)) << err;
  srv.accept_one();
  EXPECT_EQ(srv.get(5), "S8\rO\r");

  // a frame split over two writes, a filtered ID, a malformed line, a bare CR (command reply)
  srv.put("t0A0611223");
  srv.put("3445566\rt10020102\rt0AZ1FF\r\rt0A0201\r\r");
  abs_can_frame_t f;
  ASSERT_TRUE(receive_within(&t, &f));
  EXPECT_EQ(f.id, 0x0A0u);
  EXPECT_EQ(f.dlc, 6u);
  EXPECT_EQ(f.data[0], 0x11u);
  EXPECT_EQ(f.data[5], 0x66u);
  // 0x100 is filtered out; "t0AZ1FF" (bad hex) and "t0A0201" (DLC 2, one byte) are malformed
  EXPECT_FALSE(receive_within(&t, &f, 20));
  EXPECT_EQ(t.error_frames, 2u);

  abs_can_frame_t o{};
  o.id = 0x123;
  o.dlc = 4;
  o.data[0] = 0xAA; o.data[1] = 0xBB; o.data[2] = 0x0C; o.data[3] = 0xD0;
  ASSERT_EQ(abs_can_transport_send(&t, &o), HAL_CAN_OK);
  EXPECT_EQ(srv.get(14), "t1234AABB0CD0\r");

  // close: "C\r", then the transport waits for the peer to hang up (here at once)
  std::thread peer([&] {
    EXPECT_EQ(srv.get(2), "C\r");
    close(srv.cfd);
    srv.cfd = -1;
  });
  const int64_t t0 = abs_monotonic_ns();
  abs_can_transport_close(&t);
  peer.join();
  EXPECT_LT(abs_monotonic_ns() - t0, 1500000000LL) << "close waited for its 2 s limit instead of the hang-up";
}

TEST(Slcan, SendToAPeerThatIsGoneFailsWithoutSignal) {
  Server srv;
  abs_can_transport_config_t cfg{};
  cfg.kind = ABS_CAN_TRANSPORT_SLCAN;
  const std::string iface = "unix:" + srv.path;
  cfg.iface = iface.c_str();
  abs_can_transport_t t;
  char err[256] = "";
  ASSERT_TRUE(abs_can_transport_open(&t, &cfg, err, sizeof err)) << err;
  srv.accept_one();
  close(srv.cfd);
  srv.cfd = -1;
  abs_can_frame_t o{};
  o.id = 0x100;
  o.dlc = 1;
  hal_can_status_t st = HAL_CAN_OK;
  for (int i = 0; i < 10 && st == HAL_CAN_OK; ++i) st = abs_can_transport_send(&t, &o);  // no SIGPIPE
  EXPECT_EQ(st, HAL_CAN_ERR_HW);
  abs_can_transport_close(&t);
}

TEST(Slcan, MissingDeviceIsAClearError) {
  abs_can_transport_config_t cfg{};
  cfg.kind = ABS_CAN_TRANSPORT_SLCAN;
  cfg.iface = "/nonexistent/ttyACM9";
  abs_can_transport_t t;
  char err[256] = "";
  EXPECT_FALSE(abs_can_transport_open(&t, &cfg, err, sizeof err));
  EXPECT_NE(std::string(err).find("SLCAN: cannot open /nonexistent/ttyACM9"), std::string::npos) << err;
  abs_can_transport_kind_t k;
  EXPECT_TRUE(abs_can_transport_kind_from_name("slcan", &k));
  EXPECT_EQ(k, ABS_CAN_TRANSPORT_SLCAN);
}

namespace {
abs_hil::RtTiming free_run() {
  abs_hil::RtTiming t;
  t.free_running = true;
  t.periods = 10000;
  t.period_us = 1000.0;
  t.latency_samples = 2000;
  t.latency_p50_us = 300;
  t.latency_p99_us = 1100;  // the BCU's phase alone adds up to a period
  t.cmd_samples = 2000;
  t.status_frames = 1000;
  t.bcu_period_est_us = 1000.2;
  return t;
}
}  // namespace

TEST(FreeRunningVerdict, ValidWithinLimits) {
  abs_hil::RtTiming t = free_run();
  abs_hil::judge(t);
  EXPECT_TRUE(t.valid) << (t.reasons.empty() ? "" : t.reasons[0]);
  const abs_hil::Json j = abs_hil::timing_json(t);
  ASSERT_TRUE(j.contains("free_running")) << j.dump(2);
  EXPECT_EQ(j.at("free_running").at("cmd_samples"), 2000) << j.dump(2);
  EXPECT_EQ(j.at("verdict"), "valid");
  EXPECT_NE(abs_hil::verdict_line(t).find("free-running: 2000 commands"), std::string::npos);
}

TEST(FreeRunningVerdict, StaleCommandsAreLateAnswers) {
  abs_hil::RtTiming t = free_run();
  t.stale_commands = 60;  // 0.6 % of the periods
  abs_hil::judge(t);
  EXPECT_EQ(t.late_answers, 60u);
  EXPECT_FALSE(t.valid);
}

TEST(FreeRunningVerdict, LatencyOverTwoPeriodsSilenceOrNoStatusDegrade) {
  abs_hil::RtTiming a = free_run();
  a.latency_p99_us = 2100;
  abs_hil::judge(a);
  EXPECT_FALSE(a.valid);
  abs_hil::RtTiming b = free_run();
  b.bcu_silences = 1;
  abs_hil::judge(b);
  EXPECT_FALSE(b.valid);
  abs_hil::RtTiming c = free_run();
  c.status_frames = 0;
  abs_hil::judge(c);
  EXPECT_FALSE(c.valid);
  abs_hil::RtTiming d = free_run();
  d.latency_samples = 0;
  abs_hil::judge(d);
  EXPECT_FALSE(d.valid);
}
