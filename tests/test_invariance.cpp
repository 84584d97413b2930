// Rigid-motion invariance of every term and Euler homogeneity of the measures.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "energy/measures.h"
#include "support_meshes.h"

using namespace rbc;
using energy::TermForm;

namespace {

class Invariance : public ::testing::TestWithParam<TermForm> {};

TEST_P(Invariance, EveryTermHasZeroNetForceAndTorqueAndIgnoresRigidMotion) {
  test::PerturbedSfs m(3, 0.02);
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(GetParam()), true);
  const int nv = m.sfs.mesh.num_vertices();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<double> moved(m.x.size()), g(m.x.size());
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d p =
        R * Eigen::Vector3d(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2]) + Eigen::Vector3d(0.3, -1.2, 2.0);
    for (int k = 0; k < 3; ++k) moved[3 * i + k] = p[k];
  }
  for (int t = 0; t < static_cast<int>(model.terms().size()); ++t) {
    SCOPED_TRACE(model.terms()[t]->name());
    const double e = model.evaluate(m.x, g, t).total;
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    double scale = 0;
    for (int i = 0; i < nv; ++i) {
      const Eigen::Vector3d gi(g[3 * i], g[3 * i + 1], g[3 * i + 2]), xi(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2]);
      force += gi;
      torque += xi.cross(gi);
      scale += gi.norm() * (1 + xi.norm());
    }
    EXPECT_LT(force.norm(), 1e-11 * scale);
    EXPECT_LT(torque.norm(), 1e-11 * scale);
    EXPECT_NEAR(model.evaluate(moved, {}, t).total, e, 1e-11 * std::max(1.0, std::abs(e)));
  }
}

INSTANTIATE_TEST_SUITE_P(BothForms, Invariance, ::testing::Values(TermForm::Classic, TermForm::Nonlinear),
                         [](const auto& param_info) {
                           return param_info.param == TermForm::Classic ? "classic" : "nonlinear";
                         });

// x·∇Q = k Q for a measure homogeneous of degree k in the coordinates.
template <class Measure>
double euler_ratio(const Measure& measure, const test::PerturbedSfs& m) {
  geometry::Geometry g(m.sfs.mesh);
  g.update(m.x, geometry::kAngles | geometry::kVolume);
  geometry::Adjoint adj;
  adj.reset(m.sfs.mesh);
  energy::AdjointSink sink{adj};
  measure.chain(g, 1.0, sink);
  std::vector<double> grad(m.x.size(), 0.0);
  g.backprop(adj, grad);
  double xg = 0;
  for (std::size_t i = 0; i < grad.size(); ++i) xg += m.x[i] * grad[i];
  return xg / measure.value(g);
}

TEST(Homogeneity, AreaVolumeAndAreaDifferences) {
  test::PerturbedSfs m(4, 0.01);
  EXPECT_NEAR(euler_ratio(energy::TotalAreaMeasure{}, m), 2.0, 1e-12);
  EXPECT_NEAR(euler_ratio(energy::VolumeMeasure{}, m), 3.0, 1e-12);
  EXPECT_NEAR(euler_ratio(energy::DdadMeasure{0.002}, m), 1.0, 1e-12);  // D0 Σ l θ: θ scale-free
  EXPECT_NEAR(euler_ratio(energy::DiadMeasure{0.002, 0}, m), 1.0, 1e-12);
}

TEST(Homogeneity, ClassicBendingIsScaleInvariant) {
  test::PerturbedSfs m(3, 0.01);
  auto p = test::only(energy::Property::Bending, energy::LawKind::Quadratic);
  energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
  std::vector<double> g(m.x.size());
  const double e = model.evaluate(m.x, g).total;
  double xg = 0;
  for (std::size_t i = 0; i < g.size(); ++i) xg += m.x[i] * g[i];
  EXPECT_NEAR(xg / e, 0.0, 1e-12);
}

}  // namespace
