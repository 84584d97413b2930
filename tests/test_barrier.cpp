// The barrier integral Φ_n against independent long-double quadrature, and its derivatives.
#include <gtest/gtest.h>

#include "energy/barrier_integral.h"
#include "energy/law.h"
#include "support_quadrature.h"

using rbc::energy::BarrierIntegral;
using rbc::energy::BarrierLaw;

namespace {

// The seven limit sets of the default model (docs/model.md §5.4): spring, bending, areas, volume, DDAD, DIAD.
const std::vector<std::pair<double, double>> kLimits = {{-0.8, 1.5},      {-2.5, 2.5},          {-0.96, 5.25},
                                                        {-0.992, 14.625}, {-1.1536e-3, 1.7e-2}, {-1.7575e-3, 2.59e-2}};

class BarrierAllLimits : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(BarrierAllLimits, PhiMatchesQuadratureFromTinyToNearTheLimit) {
  const auto [set, n] = GetParam();
  const auto [L, U] = kLimits[set];
  const BarrierIntegral B(L, U, n);
  for (double t : {1e-9, 1e-6, 1e-3, 0.01, 0.1, 0.2, 0.25, 0.3, 0.5, 0.9, 0.99, 0.999})
    for (double d : {t * L, t * U}) {
      const double ref = static_cast<double>(rbc::test::barrier_phi_reference(d, L, U, n));
      // Near a pole Φ is ill-conditioned in δ itself: relative sensitivity ~ 1/(1 − t).
      const double tol = 1e-13 / (1 - t);
      EXPECT_NEAR(B.phi(d) / ref, 1.0, tol) << "limits (" << L << ", " << U << ") n=" << n << " δ=" << d;
    }
}

TEST_P(BarrierAllLimits, SeriesAndClosedFormAgreeWhereTheyMeet) {
  const auto [set, n] = GetParam();
  const auto [L, U] = kLimits[set];
  const BarrierIntegral B(L, U, n);
  const double r = 0.25 * std::min(-L, U);
  for (double d : {r, -r, 0.5 * r, -0.5 * r}) EXPECT_NEAR(B.phi_series(d) / B.phi_closed(d), 1.0, 1e-13);
}

// The piecewise table phi() uses inside the series radius against the 64-term series it was made
// from, across every piece (their centres, edges and between) and at the pieces' joins.
TEST_P(BarrierAllLimits, TableMatchesTheSeriesAcrossItsPieces) {
  const auto [set, n] = GetParam();
  const auto [L, U] = kLimits[set];
  const BarrierIntegral B(L, U, n);
  const double R = B.series_radius();
  double worst = 0;
  for (int i = -1000; i <= 1000; ++i) {
    const double d = R * i / 1000.0;
    if (d == 0) continue;
    worst = std::max(worst, std::abs(B.phi_table(d) / B.phi_series(d) - 1));
  }
  EXPECT_LT(worst, 1e-15) << "limits (" << L << ", " << U << ") n=" << n;
  for (double d : {1e-150, -1e-150, 1e-12 * R, -R, R}) EXPECT_NEAR(B.phi_table(d) / B.phi_series(d), 1.0, 1e-15) << d;
  EXPECT_EQ(B.phi_table(0.0), 0.0);
}

TEST_P(BarrierAllLimits, ForceAndStiffnessAreTheDerivatives) {
  const auto [set, n] = GetParam();
  const auto [L, U] = kLimits[set];
  const BarrierIntegral B(L, U, n);
  for (double t : {0.05, 0.3, 0.7, 0.95})
    for (double d : {t * L, t * U}) {
      const double h = 1e-5 * std::min(d - L, U - d);
      const double dphi = (B.phi(d + h) - B.phi(d - h)) / (2 * h);
      const double dF = (B.force(d + h) - B.force(d - h)) / (2 * h);
      EXPECT_NEAR(dphi / B.force(d), 1.0, 1e-7) << d;
      EXPECT_NEAR(dF / B.stiffness(d), 1.0, 1e-7) << d;
    }
  // Eq. 20: F'(0) = r^n (in units of k̂).
  EXPECT_NEAR(B.stiffness(0) / std::pow(B.ratio(), n), 1.0, 1e-14);
}

std::string limit_set_name(const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
  static const char* names[] = {"spring", "bending", "area", "volume", "ddad", "diad"};
  return std::string(names[std::get<0>(info.param)]) + "_n" + std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(AllSetsAllN, BarrierAllLimits,
                         ::testing::Combine(::testing::Range(0, 6), ::testing::Range(1, 5)), limit_set_name);

TEST(Barrier, PureLawIsInfiniteOutsideItsLimitsNeverNaN) {
  const BarrierLaw law(2.0, -0.8, 1.5, 2, /*continued=*/false);
  for (double d : {-0.8, -0.9, 1.5, 2.0, -100.0}) {
    const auto v = law(d);
    EXPECT_TRUE(std::isinf(v.u) && v.u > 0) << d;
    EXPECT_FALSE(std::isnan(v.du)) << d;
  }
}

TEST(Barrier, ContinuationIsC2AtTheSwitchAndFiniteBeyondTheLimit) {
  for (int n = 1; n <= 4; ++n) {
    const BarrierLaw pure(3.0, -0.96, 5.25, n, false), cont(3.0, -0.96, 5.25, n, true, 0.98);
    for (double s : {cont.continuation().lower_switch(), cont.continuation().upper_switch()}) {
      EXPECT_DOUBLE_EQ(s / (s < 0 ? -0.96 : 5.25), 0.98);
      const double h = 1e-9 * std::abs(s);
      const auto in = cont(s - std::copysign(h, s)), out = cont(s + std::copysign(h, s)), p = pure(s);
      // Value, slope and curvature continuous across the switch (C²).
      EXPECT_NEAR(in.u / out.u, 1.0, 1e-6);
      EXPECT_NEAR(in.du / out.du, 1.0, 1e-6);
      EXPECT_NEAR(in.d2u / out.d2u, 1.0, 1e-5);
      EXPECT_NEAR(out.d2u / p.d2u, 1.0, 1e-5);
      // Beyond the limit itself: finite, and the Taylor polynomial of the pure law at the switch.
      const double beyond = s < 0 ? -2.0 : 10.0, dh = beyond - s;
      const auto b = cont(beyond);
      EXPECT_TRUE(std::isfinite(b.u));
      EXPECT_NEAR(b.u, p.u + p.du * dh + 0.5 * p.d2u * dh * dh, 1e-9 * std::abs(b.u));
    }
    // Inside, both forms are identical.
    EXPECT_EQ(cont(0.5).u, pure(0.5).u);
  }
}

}  // namespace
