#include "abs_hil/trace.hpp"

#include <cstdio>

#include <unistd.h>

namespace abs_hil {

void write_trace_header(std::ostream& o, int n) {
  o << "t,V,s,ax,demand,caution";
  for (int w = 0; w < n; ++w)
    for (const char* c : {"w", "slip", "mu", "P", "cmd", "lambda_ref", "x2d", "u", "trig", "d1_hat", "d2_hat",
                          "d1_true", "d2_true", "mode"})
      o << ',' << c << w;
  o << '\n';
}

void write_trace_row(std::ostream& o, const abs_plant::PlantState& st, int n, const double* held,
                     const TraceBcuSignals* sig, double g2, bool caution) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.4f,%.5f,%.4f,%.4f,%.1f,%d", st.t, st.V, st.s, st.ax, st.demand_pa,
                caution ? 1 : 0);
  o << buf;
  for (int w = 0; w < n; ++w) {
    const auto& ws = st.wheel[w];
    if (sig) {
      const TraceBcuSignals& g = sig[w];
      double d1 = g.g1 > 0 ? ws.lambda_dot - (g.f1 + g.g1 * ws.P) : 0.0;
      double d2 = ws.P_dot - g2 * held[w];
      std::snprintf(buf, sizeof buf, ",%.4f,%.5f,%.5f,%.1f,%.3f,%.5f,%.1f,%.3f,%d,%.4f,%.1f,%.4f,%.1f,%d", ws.w,
                    ws.slip, ws.mu, ws.P, held[w], g.lambda_ref, g.x2d_pa, g.u_radps, g.triggered ? 1 : 0, g.d1_hat,
                    g.d2_hat, d1, d2, g.mode);
    } else {
      std::snprintf(buf, sizeof buf, ",%.4f,%.5f,%.5f,%.1f,%.3f,,,,,,,,,", ws.w, ws.slip, ws.mu, ws.P, held[w]);
    }
    o << buf;
  }
  o << '\n';
}

void show_progress(int& last, const abs_plant::PlantState& st, double v0) {
  int decile = int(10.0 * (1.0 - st.V / v0));
  if (decile != last) {
    last = decile;
    const bool tty = isatty(STDERR_FILENO) != 0;
    std::fprintf(stderr, "%sprogress t=%6.2f s  V=%5.1f m/s  s=%7.1f m%s", tty ? "\r\033[K" : "", st.t, st.V, st.s,
                 tty ? "" : "\n");
  }
}

void end_progress() {
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
}

}  // namespace abs_hil
