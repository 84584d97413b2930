// Analytic gradient of every term, both forms, n̂ = 1…4, on randomly perturbed level-3 and -4
// meshes: 5-point central differences (relative error < 1e-6) and the Taylor test (remainder
// falls 4× per halving), plus an independent per-coordinate difference written here.
#include <gtest/gtest.h>

#include <random>

#include "energy/gradient_check.h"
#include "support_meshes.h"

using namespace rbc;
using energy::TermForm;

namespace {

struct Case {
  TermForm form;
  int n, level;
};

class EveryTerm : public ::testing::TestWithParam<Case> {};

void check_all_terms(energy::Model& model, const std::vector<double>& x) {
  std::size_t paper_terms = 0;  // every property but the external ones (the load: tests/test_load.cpp)
  for (const auto& i : energy::properties()) paper_terms += !i.external;
  ASSERT_EQ(model.terms().size(), paper_terms);
  for (int t = 0; t < static_cast<int>(model.terms().size()); ++t) {
    const energy::GradientCheck c = energy::check_gradient(model, x, t);
    SCOPED_TRACE(c.term);
    EXPECT_TRUE(std::isfinite(c.energy));
    EXPECT_LT(c.fd_rel_error, 1e-6) << "g·d " << c.directional;
    EXPECT_NEAR(c.taylor_slope, 2.0, 0.1);
  }
}

TEST_P(EveryTerm, MatchesFiniteDifferencesAndTaylor) {
  const Case k = GetParam();
  test::PerturbedSfs m(k.level, 0.01, 7 + k.n);
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(k.form, k.n), true);
  check_all_terms(model, m.x);
}

INSTANTIATE_TEST_SUITE_P(FormsPowersLevels, EveryTerm,
                         ::testing::Values(Case{TermForm::Classic, 1, 3}, Case{TermForm::Classic, 1, 4},
                                           Case{TermForm::Nonlinear, 1, 3}, Case{TermForm::Nonlinear, 2, 3},
                                           Case{TermForm::Nonlinear, 3, 3}, Case{TermForm::Nonlinear, 4, 3},
                                           Case{TermForm::Nonlinear, 1, 4}, Case{TermForm::Nonlinear, 2, 4},
                                           Case{TermForm::Nonlinear, 3, 4}, Case{TermForm::Nonlinear, 4, 4}),
                         [](const auto& param_info) {
                           const Case& k = param_info.param;
                           return std::string(k.form == TermForm::Classic ? "classic" : "nonlinear") + "_n" +
                                  std::to_string(k.n) + "_level" + std::to_string(k.level);
                         });

TEST(Gradients, OptionVariantsToo) {
  // Level 4: uniform references (l0 = 0.251 µm) only fit edges of that size.
  test::PerturbedSfs m(4, 0.01);
  for (TermForm form : {TermForm::Classic, TermForm::Nonlinear}) {
    auto p = test::all_terms(form);
    p.references = energy::References::Uniform;
    p.bending_scale = energy::BendingScale::Pi;
    p.diad_smoothing = 1e-3;
    p.m0 = 0.5;
    p.pow_q = 2;
    energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
    check_all_terms(model, m.x);
  }
}

// Independent of gradient_check: plain central differences on single coordinates of the total.
TEST(Gradients, TotalAgreesWithCoordinateDifferences) {
  test::PerturbedSfs m(3, 0.01);
  for (TermForm form : {TermForm::Classic, TermForm::Nonlinear}) {
    auto p = test::all_terms(form);
    p.diad_smoothing = 1e-3;  // smooth, so single-coordinate steps cross no kink
    energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
    std::vector<double> g(m.x.size()), x = m.x;
    model.evaluate(m.x, g);
    double gmax = 0;
    for (double v : g) gmax = std::max(gmax, std::abs(v));
    std::mt19937 rng(3);
    for (int k = 0; k < 30; ++k) {
      const std::size_t i = rng() % x.size();
      const double h = 1e-6;
      x[i] = m.x[i] + h;
      const double up = model.evaluate(x).total;
      x[i] = m.x[i] - h;
      const double down = model.evaluate(x).total;
      x[i] = m.x[i];
      EXPECT_NEAR((up - down) / (2 * h), g[i], 1e-6 * gmax) << "coordinate " << i;
    }
  }
}

TEST(Gradients, AllTermsVanishAtTheStressFreeReferenceExceptTheGlobalTargets) {
  // At the SFS every spring and triangle is at rest, so those gradients are exactly zero.
  test::PerturbedSfs m(3, 0.0);
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(TermForm::Nonlinear), true);
  std::vector<double> g(m.x.size());
  for (int t : {0, 2}) {  // spring, local area
    const auto e = model.evaluate(m.x, g, t);
    EXPECT_EQ(e.total, 0.0);
    for (double v : g) ASSERT_NEAR(v, 0.0, 1e-12);
  }
}

}  // namespace
