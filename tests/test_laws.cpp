// The classic WLC–POW spring law (docs/model.md §4.1).
#include <gtest/gtest.h>

#include <cmath>

#include "energy/law.h"

using rbc::energy::WlcPowLaw;

namespace {

constexpr double kEpsJ = 4.142e-21;

// docs/model.md §4.1 table: persistence lengths consistent with ks = 2.5e-6 N/m, l0 = 0.251 µm.
TEST(WlcPow, PersistenceLengthFromShearModulusMatchesModelTable) {
  const double ks = 2.5e-6 / (kEpsJ / 1e-12);  // ε/µm²
  struct Row {
    double x0;
    int q;
    double p_nm;
  };
  for (const Row& r : {Row{1 / 2.2, 1, 8.288}, Row{1 / 2.2, 2, 11.275}, Row{0.4, 1, 6.203}, Row{0.4, 2, 8.617}}) {
    const WlcPowLaw law(ks, 0.251, r.x0, r.q, false);
    const double p_nm = 1.0 / law.kbt_over_p() * 1e3;  // kBT = 1 ε, lengths in µm
    EXPECT_NEAR(p_nm, r.p_nm, 0.0015) << "x0 " << r.x0 << " q " << r.q;
  }
}

TEST(WlcPow, RestAtReferenceAndLinearModulusIsFourOverRootThreeKsL0Squared) {
  const double ks = 600, l0 = 0.251;
  for (double x0 : {1 / 2.2, 0.4})
    for (int q : {1, 2, 3}) {
      const WlcPowLaw law(ks, l0, x0, q, false);
      const auto v = law(0.0);
      EXPECT_NEAR(v.u, 0.0, 1e-14);
      EXPECT_NEAR(v.du, 0.0, 1e-12);
      // Energy of a spring of rest length l0 is l0 w(δ): K_s = l0 w''(0) = (4/√3) ks l0² (docs/model.md §4.1).
      EXPECT_NEAR(l0 * v.d2u / (4 / std::sqrt(3.0) * ks * l0 * l0), 1.0, 1e-12);
    }
}

TEST(WlcPow, DerivativesMatchFiniteDifferencesAndDivergeAtFullExtension) {
  const WlcPowLaw law(600, 0.251, 1 / 2.2, 1, false);
  for (double d : {-0.5, -0.1, 0.2, 0.8, 1.1}) {
    const double h = 1e-6;
    EXPECT_NEAR((law(d + h).u - law(d - h).u) / (2 * h) / law(d).du, 1.0, 1e-7);
    EXPECT_NEAR((law(d + h).du - law(d - h).du) / (2 * h) / law(d).d2u, 1.0, 1e-7);
  }
  EXPECT_TRUE(std::isinf(law(1.2).u));  // s = x0 (1 + δ) = 1
  EXPECT_TRUE(std::isinf(law(-1.0).u));
  const WlcPowLaw cont(600, 0.251, 1 / 2.2, 1, true);
  EXPECT_TRUE(std::isfinite(cont(1.5).u));
}

}  // namespace
