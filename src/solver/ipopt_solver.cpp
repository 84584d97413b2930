#include "solver/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <cmath>
#include <map>
#include <set>

#include "geometry/hessians.h"
#include "util/interrupt.h"

namespace rbc::solver {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// A hard constraint Q(x) = target, Q one of the problem's global measures.
struct Constraint {
  const energy::GlobalMeasure* measure;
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

// Variables z = (x, s): the 3·#V coordinates and one lifted variable s_k per curved global objective
// term (ΔA, ΔA′), tied to its measure by the constraint Q_k(x) − s_k = 0. The lifted terms' stiffness then
// sits on the Hessian diagonal instead of in a dense rank-one block, so the Hessian stays sparse and
// carries the Gauss–Newton curvature of every objective term.
class MembraneNlp final : public Ipopt::TNLP {
 public:
  MembraneNlp(Problem& problem, const Options& o, Monitor& mon, Result& r)
      : problem_(problem),
        x0_(problem.x()),
        o_(o),
        mon_(mon),
        r_(r),
        nx_(static_cast<Index>(x0_.size())),
        pattern_(problem.mesh()),
        last_finite_(x0_) {
    const auto& p = problem.params();
    using energy::Property;
    hard_ = {{&problem.global_measure(Property::TotalArea), p.A0}, {&problem.global_measure(Property::Volume), p.V0}};
    if (o.constrain_delta_a) hard_.push_back({&problem.global_measure(Property::Ddad), p.dA0});
    const auto& terms = problem.model().terms();
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const energy::GlobalTerm* global = terms[i]->global();
      bool hard = false;
      for (const auto& c : hard_) hard |= c.measure->property() == terms[i]->property();
      // A linear global term (a load) has no stiffness to move to the diagonal: lifted, its
      // variable would have no curvature at all. It stays in the objective, on x.
      if (!global || terms[i]->law() == energy::LawKind::Linear)
        direct_mask_ |= 1u << i;
      else if (!hard)
        lifted_.push_back(global), lifted_mask_ |= 1u << i;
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
    for (std::size_t k = 0; k < lifted_.size(); ++k) z[nx_ + k] = problem_.measure_value(lifted_[k]->measure(), x0_);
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
    const std::span<const double> x(z, nx_);
    for (std::size_t k = 0; k < hard_.size(); ++k)
      g[k] = problem_.measure_value(*hard_[k].measure, x) - hard_[k].target;
    for (std::size_t k = 0; k < lifted_.size(); ++k)
      g[hard_.size() + k] = problem_.measure_value(lifted_[k]->measure(), x) - z[nx_ + k];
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
    const std::span<const double> x(z, nx_);
    for (Index k = 0; k < C; ++k)
      problem_.measure_gradient(*hard_[k].measure, x, std::span<double>(values + k * nx_, nx_));
    for (std::size_t k = 0; k < lifted_.size(); ++k)
      problem_.measure_gradient(lifted_[k]->measure(), x, std::span<double>(values + (C + k) * nx_, nx_));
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
    problem_.gauss_newton(std::span<const double>(z, nx_), sink, direct_mask_ | lifted_mask_);
    for (std::size_t k = 0; k < lifted_.size(); ++k)
      values[nh + k] = obj_factor * std::max(0.0, lifted_[k]->law_of_measure(z[nx_ + k]).d2u);
    // The exact curvature of the hard A and V constraints, λ_k ∇²c_k: without it Ipopt's steps
    // ignore how the constraint surface bends and it can end at "acceptable" (‖∇L‖∞ ~ 1e-3) on
    // vesicles. ΔA's (bilayer couple) is left out: it is not needed for convergence here.
    const std::span<const double> x(z, nx_);
    for (std::size_t k = 0; k < hard_.size(); ++k) {
      HessianSink constraint(pattern_, values, lambda[k]);
      const geometry::HessianBlock add = [&constraint](int a, int b, const double* m) { constraint.add(a, b, m); };
      const energy::Property p = hard_[k].measure->property();
      if (p == energy::Property::TotalArea) geometry::total_area_hessian(problem_.mesh(), x, add);
      if (p == energy::Property::Volume) geometry::volume_hessian(problem_.mesh(), x, add);
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (!x_.empty()) {  // the history row carries the whole energy, lifted terms included
      std::vector<double> g;
      const energy::Evaluation e = problem_.evaluate(x_, g);
      mon_.record(iter, mon_.elapsed(), x_, e, g, true);
    }
    if (interrupt_requested())
      r_.stop_reason = "interrupted";
    else if (problem_.evaluations() >= o_.max_evaluations)
      r_.stop_reason = "max_evaluations";
    else if (iter >= o_.ipopt_max_iterations)
      r_.stop_reason = "max_iterations";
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
    f_ = problem_.evaluate(x_, g_, direct_mask_).total;
    for (std::size_t k = 0; k < lifted_.size(); ++k) f_ += lifted_[k]->law_of_measure(s_[k]).u;
    have_f_ = true;
    if (std::isfinite(f_)) last_finite_ = x_;
  }
  Problem& problem_;
  const std::vector<double> x0_;
  const Options& o_;
  Monitor& mon_;
  Result& r_;
  Index nx_;
  HessianPattern pattern_;
  std::vector<Constraint> hard_;
  std::vector<const energy::GlobalTerm*> lifted_;
  unsigned direct_mask_ = 0, lifted_mask_ = 0;  // terms evaluated on x; terms on their lifted variable
  std::vector<double> x_, s_, g_, last_finite_;
  double f_ = 0;
  bool have_f_ = false;
  Index iterations_ = 0;
};

}  // namespace

Result ipopt(Problem& problem, const Options& o, Monitor& mon) {
  Result r;
  r.constrained = true;
  const std::vector<double> x0 = problem.x();
  Ipopt::SmartPtr<MembraneNlp> nlp = new MembraneNlp(problem, o, mon, r);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);  // no console output
  app->Options()->SetStringValue("linear_solver", "mumps");                           // the only one Debian's Ipopt has
  app->Options()->SetIntegerValue("mumps_pivot_order",
                                  6);  // Ipopt 3.11 with MUMPS: the default ordering can ask for 150 GB
  app->Options()->SetStringValue("nlp_scaling_method", "none");  // tolerances in our own units
  app->Options()->SetNumericValue("tol", o.gtol);
  app->Options()->SetNumericValue("dual_inf_tol", o.gtol);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
  app->Options()->SetNumericValue("acceptable_tol", o.gtol);
  app->Options()->SetIntegerValue("acceptable_iter", 0);
  app->Options()->SetIntegerValue("max_iter", static_cast<int>(o.ipopt_max_iterations));  // ≤ 1e9 by its range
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
