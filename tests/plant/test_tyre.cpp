// Tyre models: peaks against SPEC section 2, symmetry, clamping, refusal of C = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "abs_plant/tyre.hpp"

using abs_plant::TyreModel;

namespace {
const TyreModel kDry = TyreModel::make_burckhardt(1.2801, 23.99, 0.52);
const TyreModel kWet = TyreModel::make_burckhardt(0.857, 33.822, 0.347);
const TyreModel kIce = TyreModel::make_burckhardt(0.05, 306.39, 0.0);
}  // namespace

TEST(plant_tyre, BurckhardtDryPeakMatchesSpec) {
  const auto p = kDry.peak();
  EXPECT_NEAR(p.mu_peak, 1.170, 5e-4);
  EXPECT_NEAR(p.lambda_peak, 0.170, 5e-4);
  // The peak is where the analytic slope vanishes: lambda = ln(c1 c2 / c3) / c2.
  EXPECT_NEAR(p.lambda_peak, std::log(1.2801 * 23.99 / 0.52) / 23.99, 1e-7);
  EXPECT_NEAR(kDry.dmu(p.lambda_peak), 0.0, 1e-6);
}

TEST(plant_tyre, BurckhardtWetPeakMatchesSpec) {
  const auto p = kWet.peak();
  EXPECT_NEAR(p.mu_peak, 0.801, 5e-4);
  EXPECT_NEAR(p.lambda_peak, 0.131, 5e-4);
  EXPECT_NEAR(p.lambda_peak, std::log(0.857 * 33.822 / 0.347) / 33.822, 1e-7);
}

TEST(plant_tyre, BurckhardtIceHasNoInteriorPeak) {
  const auto p = kIce.peak();
  EXPECT_DOUBLE_EQ(p.lambda_peak, 1.0);
  EXPECT_NEAR(p.mu_peak, 0.05, 1e-9);
  EXPECT_NEAR(kIce.mu(0.05), 0.05, 1e-7);  // saturated already at the desired slip
}

TEST(plant_tyre, NumericPeakAgreesWithClosedForm) {
  for (const TyreModel* m : {&kDry, &kWet, &kIce}) {
    const auto a = m->peak(), n = m->numeric_peak();
    EXPECT_NEAR(a.lambda_peak, n.lambda_peak, 1e-7);
    EXPECT_NEAR(a.mu_peak, n.mu_peak, 1e-12);
  }
  // A Burckhardt curve that falls from the start peaks at lambda = 0.
  const TyreModel falling = TyreModel::make_burckhardt(0.1, 1.0, 0.5);
  EXPECT_NEAR(falling.peak().lambda_peak, 0.0, 1e-9);
  EXPECT_NEAR(falling.peak().mu_peak, 0.0, 1e-9);
}

TEST(plant_tyre, DesiredSlipFrictionBelowPeak) {
  EXPECT_NEAR(kDry.mu(0.12), 1.1458, 1e-4);
  EXPECT_NEAR(kWet.mu(0.10), 0.7932, 1e-4);
  EXPECT_LT(kDry.mu(0.12), kDry.peak().mu_peak);
}

TEST(plant_tyre, PacejkaPeakIsDAtTheAnalyticSlip) {
  const TyreModel m = TyreModel::make_pacejka(10.0, 1.9, 1.0, 0.97);
  const auto p = m.peak();
  EXPECT_NEAR(p.mu_peak, 1.0, 1e-9);  // sin reaches 1 when C atan(phi) = pi/2
  const double phi = std::tan(M_PI / (2.0 * 1.9));
  const double bx = 10.0 * p.lambda_peak;
  EXPECT_NEAR(bx - 0.97 * (bx - std::atan(bx)), phi, 1e-4);
  EXPECT_GT(p.lambda_peak, 0.0);
  EXPECT_LT(p.lambda_peak, 1.0);
}

TEST(plant_tyre, PaperLiteralHasNoPeakInsideTheRange) {
  // Table 1 read as printed: monotone curves, maximum at full slip.
  const TyreModel dry = TyreModel::make_paper_literal(1.2801, 23.99, 0.52);
  const TyreModel wet = TyreModel::make_paper_literal(0.857, 33.822, 0.347);
  EXPECT_DOUBLE_EQ(dry.peak().lambda_peak, 1.0);
  EXPECT_NEAR(dry.peak().mu_peak, 0.9140, 1e-4);
  EXPECT_NEAR(dry.mu(0.12), 0.7675, 1e-4);
  EXPECT_DOUBLE_EQ(wet.peak().lambda_peak, 1.0);
  EXPECT_NEAR(wet.peak().mu_peak, 0.4368, 1e-4);
}

TEST(plant_tyre, PaperLiteralWithZeroCIsRefused) {
  EXPECT_THROW(TyreModel::make_paper_literal(0.05, 306.39, 0.0), std::invalid_argument);
  TyreModel m;
  m.kind = abs_plant::TyreKind::paper_literal;
  m.C = 0.0;
  try {
    m.validate();
    FAIL() << "C = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("C = 0"), std::string::npos) << e.what();
  }
}

TEST(plant_tyre, OddExtensionAndClamping) {
  for (const TyreModel* m : {&kDry, &kWet, &kIce}) {
    for (double l : {0.01, 0.1, 0.17, 0.5, 1.0}) EXPECT_DOUBLE_EQ(m->mu(-l), -m->mu(l));
    EXPECT_DOUBLE_EQ(m->mu(0.0), 0.0);
    EXPECT_DOUBLE_EQ(m->mu(3.0), m->mu(1.0));
    EXPECT_DOUBLE_EQ(m->mu(-7.0), -m->mu(1.0));
  }
}

TEST(plant_tyre, AnalyticSlopeMatchesFiniteDifference) {
  const TyreModel pj = TyreModel::make_pacejka(10.0, 1.9, 1.0, 0.97);
  const TyreModel pl = TyreModel::make_paper_literal(1.2801, 23.99, 0.52);
  for (const TyreModel* m : {&kDry, &kWet, &kIce, &pj, &pl})
    for (double l : {0.02, 0.1, 0.3, 0.8}) {
      const double h = 1e-6;
      EXPECT_NEAR(m->dmu(l), (m->mu(l + h) - m->mu(l - h)) / (2 * h), 1e-4 * (1 + std::fabs(m->dmu(l))));
    }
  EXPECT_NEAR(kDry.max_slope(), 1.2801 * 23.99 - 0.52, 1e-9);
}
