#include "solver/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <cmath>
#include <map>
#include <set>

#include "energy/measures.h"
#include "geometry/hessians.h"
#include "util/interrupt.h"

namespace rbc::solver {
namespace {

using Ipopt::Index;
using Ipopt::Number;

struct Constraint {
  energy::Property property;
  double target;
};

// Lower-triangle pattern of the 3·#V Hessian over every vertex pair an element couples, and the
// position of each 3×3 block in it.
struct HessianPattern {
  std::vector<Index> rows, cols;
  std::map<std::pair<int, int>, int> block;  // (a ≥ b) → index of entry (3a, 3b)
  explicit HessianPattern(const mesh::TriMesh& mesh) {
    std::set<std::pair<int, int>> pairs;
    for (int v = 0; v < mesh.num_vertices(); ++v) pairs.insert({v, v});
    for (const mesh::Edge& e : mesh.edges()) {
      const int h[4] = {e.v1, e.v2, e.w3, e.w4};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          if (h[i] > h[j]) pairs.insert({h[i], h[j]});
    }
    for (const auto& [a, b] : pairs) {
      block[{a, b}] = static_cast<int>(rows.size());
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (a != b || i >= j) rows.push_back(3 * a + i), cols.push_back(3 * b + j);
    }
  }
};

class HessianSink final : public energy::BlockSink {
 public:
  HessianSink(const HessianPattern& p, Number* values, double factor) : p_(p), v_(values), f_(factor) {}
  void add(int a, int b, const double* m) override {
    int k = p_.block.at({a, b});
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (a != b || i >= j) v_[k++] += f_ * m[3 * i + j];
  }

 private:
  const HessianPattern& p_;
  Number* v_;
  double f_;
};

// Variables z = (x, s): the 3·#V coordinates and one lifted variable s_k per global objective term
// (ΔA, ΔA′), tied to its measure by the constraint Q_k(x) − s_k = 0. The lifted terms' stiffness then
// sits on the Hessian diagonal instead of in a dense rank-one block, so the Hessian stays sparse and
// carries the Gauss–Newton curvature of every objective term.
class MembraneNlp final : public Ipopt::TNLP {
 public:
  MembraneNlp(energy::Model& model, const std::vector<double>& x0, const Options& o, Monitor& mon, Result& r)
      : model_(model),
        x0_(x0),
        o_(o),
        mon_(mon),
        r_(r),
        nx_(static_cast<Index>(x0.size())),
        pattern_(model.mesh()),
        geom_(model.mesh()),
        last_finite_(x0) {
    const auto& p = model.params();
    hard_ = {{energy::Property::TotalArea, p.A0}, {energy::Property::Volume, p.V0}};
    if (o.constrain_delta_a) hard_.push_back({energy::Property::Ddad, p.dA0});
    for (std::size_t i = 0; i < model.terms().size(); ++i) {
      const auto& t = *model.terms()[i];
      bool hard = false;
      for (const auto& c : hard_) hard |= c.property == t.property();
      if (!t.is_global())
        element_mask_ |= 1u << i;
      else if (!hard)
        lifted_.push_back(&t), lifted_mask_ |= 1u << i;
    }
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    const Index L = static_cast<Index>(lifted_.size());
    n = nx_ + L;
    m = static_cast<Index>(hard_.size()) + L;
    nnz_jac = m * nx_ + L;
    nnz_h = static_cast<Index>(pattern_.rows.size()) + L;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    std::fill(xl, xl + n, -2e19);
    std::fill(xu, xu + n, 2e19);
    std::fill(gl, gl + m, 0.0);
    std::fill(gu, gu + m, 0.0);
    return true;
  }
  bool get_starting_point(Index, bool, Number* z, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(x0_.begin(), x0_.end(), z);
    update(z);
    for (std::size_t k = 0; k < lifted_.size(); ++k) z[nx_ + k] = lifted_[k]->measure_value(geom_);
    return true;
  }
  bool eval_f(Index, const Number* z, bool, Number& f) override {
    objective(z);
    f = f_;
    return std::isfinite(f_);  // +inf past a limit: Ipopt cuts the step back
  }
  bool eval_grad_f(Index, const Number* z, bool, Number* g) override {
    objective(z);
    if (!std::isfinite(f_)) return false;
    std::copy(g_.begin(), g_.end(), g);
    for (std::size_t k = 0; k < lifted_.size(); ++k) g[nx_ + k] = lifted_[k]->law_of_measure(z[nx_ + k]).du;
    return true;
  }
  bool eval_g(Index, const Number* z, bool, Index, Number* g) override {
    update(z);
    for (std::size_t k = 0; k < hard_.size(); ++k) g[k] = value(hard_[k].property) - hard_[k].target;
    for (std::size_t k = 0; k < lifted_.size(); ++k)
      g[hard_.size() + k] = lifted_[k]->measure_value(geom_) - z[nx_ + k];
    return true;
  }
  bool eval_jac_g(Index, const Number* z, bool, Index m, Index, Index* rows, Index* cols, Number* values) override {
    const Index C = static_cast<Index>(hard_.size());
    if (!values) {
      Index e = 0;
      for (Index k = 0; k < m; ++k)
        for (Index i = 0; i < nx_; ++i, ++e) rows[e] = k, cols[e] = i;
      for (std::size_t k = 0; k < lifted_.size(); ++k, ++e)
        rows[e] = C + static_cast<Index>(k), cols[e] = nx_ + static_cast<Index>(k);
      return true;
    }
    update(z);
    for (Index k = 0; k < C; ++k) gradient(hard_[k].property, values + k * nx_);
    for (std::size_t k = 0; k < lifted_.size(); ++k)
      lifted_[k]->measure_gradient(geom_, std::span<double>(values + (C + k) * nx_, nx_));
    for (std::size_t k = 0; k < lifted_.size(); ++k) values[m * nx_ + k] = -1.0;
    return true;
  }
  bool eval_h(Index, const Number* z, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    const Index nh = static_cast<Index>(pattern_.rows.size());
    if (!values) {
      std::copy(pattern_.rows.begin(), pattern_.rows.end(), rows);
      std::copy(pattern_.cols.begin(), pattern_.cols.end(), cols);
      for (std::size_t k = 0; k < lifted_.size(); ++k) rows[nh + k] = cols[nh + k] = nx_ + static_cast<Index>(k);
      return true;
    }
    std::fill(values, values + nh, 0.0);
    HessianSink sink(pattern_, values, obj_factor);
    // The lifted terms add their own sparse curvature (DIAD smoothing) through the same blocks.
    model_.gauss_newton(std::span<const double>(z, nx_), sink, element_mask_ | lifted_mask_);
    for (std::size_t k = 0; k < lifted_.size(); ++k)
      values[nh + k] = obj_factor * std::max(0.0, lifted_[k]->law_of_measure(z[nx_ + k]).d2u);
    // The exact curvature of the hard A and V constraints, λ_k ∇²c_k: without it Ipopt's steps
    // ignore how the constraint surface bends and it can end at "acceptable" (‖∇L‖∞ ~ 1e-3) on
    // vesicles. ΔA's (bilayer couple) is left out: it is not needed for convergence here.
    const std::span<const double> x(z, nx_);
    for (std::size_t k = 0; k < hard_.size(); ++k) {
      HessianSink constraint(pattern_, values, lambda[k]);
      const geometry::HessianBlock add = [&constraint](int a, int b, const double* m) { constraint.add(a, b, m); };
      if (hard_[k].property == energy::Property::TotalArea) geometry::total_area_hessian(model_.mesh(), x, add);
      if (hard_[k].property == energy::Property::Volume) geometry::volume_hessian(model_.mesh(), x, add);
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (!x_.empty()) {
      std::vector<double> g(nx_);
      const energy::Evaluation e = model_.evaluate(x_, g);
      mon_.record(iter, mon_.elapsed(), x_, e, g_, true);
    }
    if (interrupt_requested())
      r_.stop_reason = "interrupted";
    else if (mon_.evaluations() >= o_.max_evaluations)
      r_.stop_reason = "max_evaluations";
    return r_.stop_reason.empty();
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* z, const Number*, const Number*, Index m,
                         const Number* g, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    r_.x.assign(z, z + nx_);
    objective(z);
    if (!std::isfinite(f_)) {  // Ipopt may end on a trial point past a limit: keep the last finite one
      r_.x = last_finite_;
      r_.message = "final Ipopt point outside a limit; reporting the last finite iterate. ";
      r_.gnorm_inf = INFINITY;
      return;
    }
    // ‖∇f + Jᵀλ‖∞ over all variables, and the largest constraint violation, in our own units.
    std::vector<double> grad(n), jac(static_cast<std::size_t>(m) * nx_ + lifted_.size());
    std::vector<Index> rows(jac.size()), cols(jac.size());
    if (!eval_grad_f(n, z, true, grad.data())) {
      r_.gnorm_inf = INFINITY;
      return;
    }
    eval_jac_g(n, z, true, m, 0, rows.data(), cols.data(), nullptr);
    eval_jac_g(n, z, true, m, 0, nullptr, nullptr, jac.data());
    for (std::size_t e = 0; e < jac.size(); ++e) grad[cols[e]] += lambda[rows[e]] * jac[e];
    r_.gnorm_inf = inf_norm(grad);
    for (Index k = 0; k < m; ++k) r_.constraint_violation = std::max(r_.constraint_violation, std::abs(g[k]));
  }
  Index iterations() const { return iterations_; }

 private:
  void objective(const Number* z) {
    if (have_f_ && std::equal(z, z + nx_, x_.begin()) && std::equal(z + nx_, z + nx_ + lifted_.size(), s_.begin()))
      return;
    x_.assign(z, z + nx_);
    s_.assign(z + nx_, z + nx_ + lifted_.size());
    f_ = mon_.evaluate(x_, g_, element_mask_).total;
    for (std::size_t k = 0; k < lifted_.size(); ++k) f_ += lifted_[k]->law_of_measure(s_[k]).u;
    have_f_ = true;
    if (std::isfinite(f_)) last_finite_ = x_;
  }
  void update(const Number* z) { geom_.update(std::span<const double>(z, nx_), geometry::kAngles | geometry::kVolume); }
  double value(energy::Property p) const {
    if (p == energy::Property::TotalArea) return geom_.total_area();
    if (p == energy::Property::Volume) return geom_.volume();
    return geom_.delta_a(model_.params().D0);
  }
  void gradient(energy::Property p, Number* out) const {
    geometry::Adjoint adj;
    adj.reset(model_.mesh());
    energy::AdjointSink sink{adj};
    if (p == energy::Property::TotalArea)
      energy::TotalAreaMeasure{}.chain(geom_, 1.0, sink);
    else if (p == energy::Property::Volume)
      energy::VolumeMeasure{}.chain(geom_, 1.0, sink);
    else
      energy::DdadMeasure{model_.params().D0}.chain(geom_, 1.0, sink);
    std::span<double> g(out, nx_);
    std::fill(g.begin(), g.end(), 0.0);
    geom_.backprop(adj, g);
  }

  energy::Model& model_;
  const std::vector<double>& x0_;
  const Options& o_;
  Monitor& mon_;
  Result& r_;
  Index nx_;
  HessianPattern pattern_;
  geometry::Geometry geom_;
  std::vector<Constraint> hard_;
  std::vector<const energy::Term*> lifted_;
  unsigned element_mask_ = 0, lifted_mask_ = 0;
  std::vector<double> x_, s_, g_, last_finite_;
  double f_ = 0;
  bool have_f_ = false;
  Index iterations_ = 0;
};

}  // namespace

Result ipopt(energy::Model& model, const std::vector<double>& x0, const Options& o, Monitor& mon) {
  Result r;
  r.constrained = true;
  Ipopt::SmartPtr<MembraneNlp> nlp = new MembraneNlp(model, x0, o, mon, r);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);  // no console output
  app->Options()->SetStringValue("linear_solver", "mumps");                           // the only one Debian's Ipopt has
  app->Options()->SetIntegerValue("mumps_pivot_order", 6);       // DEPS.md §5: the default ordering can need 150 GB
  app->Options()->SetStringValue("nlp_scaling_method", "none");  // tolerances in our own units
  app->Options()->SetNumericValue("tol", o.gtol);
  app->Options()->SetNumericValue("dual_inf_tol", o.gtol);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
  app->Options()->SetNumericValue("acceptable_tol", o.gtol);
  app->Options()->SetIntegerValue("acceptable_iter", 0);
  app->Options()->SetIntegerValue("max_iter", 100000);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.stop_reason = "solver_error";
    r.message = "Ipopt failed to initialise";
    r.x = x0;
    return r;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  if (r.x.empty()) r.x = x0;
  r.iterations = nlp->iterations();
  // One stopping rule for every solver: our own ‖∇L‖∞ ≤ gtol with the constraints met, whatever
  // Ipopt's status says (it also stops at "acceptable" points).
  if (r.stop_reason.empty() && r.gnorm_inf <= o.gtol && r.constraint_violation <= 1e-8) {
    r.converged = true;
    r.stop_reason = "gradient";
  } else if (r.stop_reason.empty()) {
    r.stop_reason = "solver_error";
  }
  r.message = "Ipopt status " + std::to_string(static_cast<int>(status)) + "; constraint violation " +
              std::to_string(r.constraint_violation);
  return r;
}

}  // namespace rbc::solver
