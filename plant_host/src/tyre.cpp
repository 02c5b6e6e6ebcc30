#include "abs_plant/tyre.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace abs_plant {

namespace {

// mu and d mu / d lambda for lambda in [0, 1].
double mu_pos(const TyreModel& m, double x) {
  switch (m.kind) {
    case TyreKind::burckhardt:
      return m.c1 * (1.0 - std::exp(-m.c2 * x)) - m.c3 * x;
    case TyreKind::pacejka: {
      const double bx = m.B * x;
      const double phi = bx - m.E * (bx - std::atan(bx));
      return m.D * std::sin(m.C * std::atan(phi));
    }
    case TyreKind::paper_literal:
      return m.D * std::sin(m.C * std::atan(m.B * x));
  }
  return 0.0;
}

double dmu_pos(const TyreModel& m, double x) {
  switch (m.kind) {
    case TyreKind::burckhardt:
      return m.c1 * m.c2 * std::exp(-m.c2 * x) - m.c3;
    case TyreKind::pacejka: {
      const double bx = m.B * x;
      const double phi = bx - m.E * (bx - std::atan(bx));
      const double dphi = m.B - m.E * (m.B - m.B / (1.0 + bx * bx));
      return m.D * std::cos(m.C * std::atan(phi)) * m.C / (1.0 + phi * phi) * dphi;
    }
    case TyreKind::paper_literal: {
      const double bx = m.B * x;
      return m.D * std::cos(m.C * std::atan(bx)) * m.C * m.B / (1.0 + bx * bx);
    }
  }
  return 0.0;
}

}  // namespace

double TyreModel::mu(double lambda) const {
  if (std::isnan(lambda)) return 0.0;
  const double x = std::clamp(lambda, -1.0, 1.0);
  return x < 0.0 ? -mu_pos(*this, -x) : mu_pos(*this, x);
}

double TyreModel::dmu(double lambda) const {
  if (std::isnan(lambda) || lambda > 1.0 || lambda < -1.0) return 0.0;
  return dmu_pos(*this, std::fabs(lambda));  // derivative of an odd function is even
}

TyrePeak TyreModel::peak() const {
  // Burckhardt has a closed-form stationary point, d mu / d lambda = 0 at
  // lambda = ln(c1 c2 / c3) / c2; it is cheap enough to call every period.
  // numeric_peak() gives the same answer (tested) and serves the other models.
  if (kind == TyreKind::burckhardt && c1 > 0.0 && c2 > 0.0) {
    if (c3 > 0.0 && c1 * c2 > c3) {
      const double l = std::log(c1 * c2 / c3) / c2;
      if (l < 1.0) return TyrePeak{l, mu_pos(*this, l)};
    }
    if (c1 * c2 > c3) return TyrePeak{1.0, mu_pos(*this, 1.0)};  // still rising at full slip (ice)
  }
  return numeric_peak();
}

TyrePeak TyreModel::numeric_peak() const {
  constexpr int kGrid = 400;
  int best = 0;
  double best_mu = mu_pos(*this, 0.0);
  for (int i = 1; i <= kGrid; ++i) {
    const double v = mu_pos(*this, static_cast<double>(i) / kGrid);
    if (v > best_mu) {
      best_mu = v;
      best = i;
    }
  }
  // Golden-section search in the bracket around the best grid point.
  double lo = std::max(0, best - 1) / static_cast<double>(kGrid);
  double hi = std::min(kGrid, best + 1) / static_cast<double>(kGrid);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - r * (hi - lo);
  double x2 = lo + r * (hi - lo);
  double f1 = mu_pos(*this, x1);
  double f2 = mu_pos(*this, x2);
  while (hi - lo > 1e-10) {
    if (f1 < f2) {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + r * (hi - lo);
      f2 = mu_pos(*this, x2);
    } else {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - r * (hi - lo);
      f1 = mu_pos(*this, x1);
    }
  }
  TyrePeak p{0.5 * (lo + hi), mu_pos(*this, 0.5 * (lo + hi))};
  // A monotone curve (ice, c3 = 0) peaks at the end of the interval.
  const double end_mu = mu_pos(*this, 1.0);
  if (end_mu >= p.mu_peak) p = TyrePeak{1.0, end_mu};
  if (best_mu > p.mu_peak) p = TyrePeak{static_cast<double>(best) / kGrid, best_mu};
  return p;
}

double TyreModel::max_slope() const {
  constexpr int kGrid = 1000;
  double m = 0.0;
  for (int i = 0; i <= kGrid; ++i) m = std::max(m, std::fabs(dmu_pos(*this, static_cast<double>(i) / kGrid)));
  return m;
}

}  // namespace abs_plant
