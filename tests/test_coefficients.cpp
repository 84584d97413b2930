// Coefficients of the default simulation set against docs/model.md §5.4 (computed there independently).
// Table II itself is checked through the CLI (cli.table2, tests/check_table2.sh).
#include <gtest/gtest.h>

#include "config/scene.h"
#include "energy/parameters.h"

using namespace rbc::energy;

namespace {

struct Row {
  Property p;
  double K, ratio, khat1, khat2, khat3;
};

TEST(Coefficients, DefaultSimulationSetMatchesModelSection54) {
  ModelParams p;
  p.ade_khat = AdeKhat::PerStage;  // the §5.4 table applies Eq. 28 with the discocyte's own limits
  const std::vector<Row> rows = {
      {Property::Spring, 87.297, 1.83333, 47.616, 25.973, 14.167},
      {Property::Bending, 6564.3, 1.16, 5658.9, 4878.4, 4205.5},
      {Property::LocalArea, 655.2, 1.19841, 546.72, 456.21, 380.68},
      {Property::TotalArea, 3.3800e7, 1.19841, 2.8204e7, 2.3535e7, 1.9638e7},
      {Property::Volume, 2.2569e6, 1.06893, 2.1114e6, 1.9752e6, 1.8478e6},
      {Property::Ddad, 1.9792e10, 50993.5, 3.8813e5, 7.6113, 1.4926e-4},
      {Property::Diad, 1.9792e10, 21969.7, 9.0088e5, 41.005, 1.8665e-3},
  };
  for (const Row& r : rows) {
    const Coefficient c = coefficient(p, r.p);
    SCOPED_TRACE(std::string(property_key(r.p)));
    EXPECT_NEAR(c.K / r.K, 1, 2e-4);
    EXPECT_NEAR(c.ratio() / r.ratio, 1, 2e-5);
    EXPECT_NEAR(c.khat(1) / r.khat1, 1, 2e-4);
    EXPECT_NEAR(c.khat(2) / r.khat2, 1, 2e-4);
    EXPECT_NEAR(c.khat(3) / r.khat3, 1, 2e-4);
  }
}

TEST(Coefficients, FixedKeepsTheDiscocyteCoefficientWhenTargetsMove) {
  ModelParams p;
  const double kd = nonlinear_khat(p, Property::Ddad);
  p.dA0 = 0.08;
  EXPECT_DOUBLE_EQ(nonlinear_khat(p, Property::Ddad), kd);
  p.ade_khat = AdeKhat::PerStage;
  EXPECT_NE(nonlinear_khat(p, Property::Ddad), kd);
}

TEST(Coefficients, HybridMovesOnlyTheDdadCoefficientWithTheStage) {
  ModelParams fixed;
  fixed.dA0 = 0.5, fixed.dA0_prime = 1.26;
  ModelParams per_stage = fixed, hybrid = fixed;
  per_stage.ade_khat = AdeKhat::PerStage;
  hybrid.ade_khat = AdeKhat::Hybrid;
  EXPECT_DOUBLE_EQ(nonlinear_khat(hybrid, Property::Ddad), nonlinear_khat(per_stage, Property::Ddad));
  EXPECT_DOUBLE_EQ(nonlinear_khat(hybrid, Property::Diad), nonlinear_khat(fixed, Property::Diad));
  EXPECT_NE(nonlinear_khat(hybrid, Property::Ddad), nonlinear_khat(fixed, Property::Ddad));
}

TEST(Coefficients, Table2ConfigIsReadInSIUnits) {
  const auto s = rbc::config::load_scene(std::string(RBC_SOURCE_DIR) + "/configs/table2.toml");
  EXPECT_NEAR(s.model.ks, 2.5e-6 / 4.142e-9, 1e-9);  // 603.57 ε/µm² (docs/model.md §1: "6.0e2")
  EXPECT_NEAR(s.model.kb, 2e-19 / 4.142e-21, 1e-9);  // 48.3 ε
  EXPECT_NEAR(s.model.kad, 7.5e-17 / 4.142e-21, 1e-6);
  EXPECT_NEAR(s.model.A0, 140, 1e-12);
  EXPECT_NEAR(s.model.D0, 0.002, 1e-15);
}

}  // namespace
