// The barrier integral Φ_n against independent long-double quadrature, and its derivatives.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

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

// The polynomial phi() uses inside the series radius against the 64-term series it was made
// from, across the whole radius and at its ends.
TEST_P(BarrierAllLimits, PolynomialMatchesTheSeriesAcrossTheRadius) {
  const auto [set, n] = GetParam();
  const auto [L, U] = kLimits[set];
  const BarrierIntegral B(L, U, n);
  const double R = B.series_radius();
  double worst = 0;
  for (int i = -1000; i <= 1000; ++i) {
    const double d = R * i / 1000.0;
    if (d == 0) continue;
    worst = std::max(worst, std::abs(B.phi_polynomial(d) / B.phi_series(d) - 1));
  }
  EXPECT_LT(worst, 1e-15) << "limits (" << L << ", " << U << ") n=" << n;
  for (double d : {1e-150, -1e-150, 1e-12 * R, -R, R})
    EXPECT_NEAR(B.phi_polynomial(d) / B.phi_series(d), 1.0, 1e-15) << d;
  EXPECT_EQ(B.phi_polynomial(0.0), 0.0);
  // The economisation's reason to be: well below the ~28 terms the series itself would need.
  EXPECT_LE(B.degree(), 22) << "limits (" << L << ", " << U << ") n=" << n;
}

// δ across and beyond everything the batch must handle: inside the radius, on it, beyond it onto
// the closed form, on the continuation, on the limits and past them (no NaN: the sanitized tests
// trap the comparisons of any code with one). 301 of them: more than one stage of 128, and not a
// multiple of any lane count.
std::vector<double> batch_deltas(double L, double U, double R) {
  std::vector<double> d;
  for (int i = 0; i < 301; ++i) {
    const double f = (i - 150) / 150.0;  // −1 … 1
    d.push_back(i % 7 == 3 ? f * (f < 0 ? -L : U) * 1.2 : f * R * 1.1);
  }
  d[0] = R, d[1] = -R, d[2] = 0, d[3] = 1e30, d[4] = L, d[5] = U, d[6] = 0.99 * L, d[7] = 0.99 * U;
  return d;
}

TEST_P(BarrierAllLimits, BatchIsBitForBitTheOneAtATimeIntegral) {
  const auto [set, n] = GetParam();
  const auto [L, U] = kLimits[set];
  const BarrierIntegral B(L, U, n);
  const std::vector<double> d = batch_deltas(L, U, B.series_radius());
  std::vector<double> phi(d.size()), force(d.size());
  B.phi_force(d.data(), static_cast<int>(d.size()), phi.data(), force.data());
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(phi[i]), std::bit_cast<std::uint64_t>(B.phi(d[i]))) << d[i];
    EXPECT_EQ(std::bit_cast<std::uint64_t>(force[i]), std::bit_cast<std::uint64_t>(B.force(d[i]))) << d[i];
  }
}

TEST_P(BarrierAllLimits, BatchIsBitForBitTheOneAtATimeLawAndNamesTheContinuation) {
  const auto [set, n] = GetParam();
  const auto [L, U] = kLimits[set];
  for (const bool continued : {false, true}) {
    const BarrierLaw law(1.7, L, U, n, continued);
    const std::vector<double> d = batch_deltas(L, U, 0.25 * std::min(-L, U));
    std::vector<double> u(d.size()), du(d.size());
    const bool extended = law.values(d.data(), static_cast<int>(d.size()), u.data(), du.data());
    EXPECT_EQ(extended, continued);  // d holds points past 98 % of both limits
    for (std::size_t i = 0; i < d.size(); ++i) {
      const auto v = law(d[i]);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(u[i]), std::bit_cast<std::uint64_t>(v.u)) << d[i];
      EXPECT_EQ(std::bit_cast<std::uint64_t>(du[i]), std::bit_cast<std::uint64_t>(v.du)) << d[i];
    }
    // Inside the radius alone nothing lies on the continuation.
    std::vector<double> inner(d.begin() + 8, d.begin() + 60);
    for (double& x : inner) x = std::clamp(x, -0.2 * std::min(-L, U), 0.2 * std::min(-L, U));
    EXPECT_FALSE(law.values(inner.data(), static_cast<int>(inner.size()), u.data(), du.data()));
  }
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
