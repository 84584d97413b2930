#include "solver/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpJournalist.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <set>

#include "geometry/hessians.h"
#include "solver/kink_continuation.h"
#include "solver/split_hinges.h"
#include "util/interrupt.h"
#include "util/memory_bound.h"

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
// Records which vertex pairs a model's Gauss–Newton blocks couple.
class PairSink final : public energy::BlockSink {
 public:
  std::set<std::pair<int, int>>& pairs;
  explicit PairSink(std::set<std::pair<int, int>>& p) : pairs(p) {}
  void add(int a, int b, const double*) override { pairs.insert({a, b}); }
};

// The hinges' pairs (every pair within {v1, v2, w3, w4}: the element terms and the A and V
// constraint curvatures) and whatever else the model's blocks couple (the vertex bending's 1-rings).
struct HessianPattern {
  std::vector<Index> rows, cols;
  std::map<std::pair<int, int>, int> block;  // (a ≥ b) → index of entry (3a, 3b)
  explicit HessianPattern(Problem& problem) {
    const mesh::TriMesh& mesh = problem.mesh();
    std::set<std::pair<int, int>> pairs;
    PairSink sink(pairs);
    problem.gauss_newton(problem.x(), sink);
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

// Adds factor × each block; under a normal frame (unit normals, Problem::set_normal_frame) the
// projected block n_a (n_aᵀ B n_b) n_bᵀ, so that Ipopt's Hessian is Π H Π like its gradient and
// Jacobian.
class HessianSink final : public energy::BlockSink {
 public:
  HessianSink(const HessianPattern& p, Number* values, double factor, std::span<const double> frame = {})
      : p_(p), v_(values), f_(factor), frame_(frame) {}
  void add(int a, int b, const double* m) override {
    int k = p_.block.at({a, b});
    double block[9];
    std::copy(m, m + 9, block);
    if (!frame_.empty()) {
      const double *na = &frame_[3 * a], *nb = &frame_[3 * b];
      double c = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) c += na[i] * m[3 * i + j] * nb[j];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) block[3 * i + j] = c * na[i] * nb[j];
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (a != b || i >= j) v_[k++] += f_ * block[3 * i + j];
  }

 private:
  const HessianPattern& p_;
  Number* v_;
  double f_;
  std::span<const double> frame_;
};

// Variables z = (x, s, p, n): the 3·#V coordinates, one lifted variable s_k per curved global
// objective term (ΔA, ΔA′), tied to its measure by the constraint Q_k(x) − s_k = 0, and the ℓ1 split
// p_j, n_j ≥ 0 of the hinges near the |θ| kink (solver/split_hinges.h) with their rows
// θ_j − p_j + n_j = 0 last. The lifted terms' stiffness sits on the Hessian diagonal instead of in a
// dense rank-one block, so the Hessian stays sparse and carries the Gauss–Newton curvature of every
// objective term.
class MembraneNlp final : public Ipopt::TNLP {
 public:
  MembraneNlp(Problem& problem, const Options& o, Monitor& mon, Result& r, const SplitHinges& split, bool curvature,
              Index first)
      : problem_(problem),
        x0_(problem.x()),
        o_(o),
        mon_(mon),
        r_(r),
        nx_(static_cast<Index>(x0_.size())),
        pattern_(problem),
        split_(split),
        H_(split.size()),
        curvature_(curvature),
        first_(first),
        R_(static_cast<Index>(problem.held_modes().size())),
        last_finite_(x0_) {
    const auto& p = problem.params();
    using energy::Property;
    for (Property held : held_measures(o)) {
      const double target = held == Property::TotalArea ? p.A0 : held == Property::Volume ? p.V0 : p.dA0;
      hard_.push_back({&problem.global_measure(held), target});
    }
    const auto& terms = problem.model().terms();
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const energy::GlobalTerm* global = terms[i]->global();
      bool hard = false;
      for (const auto& c : hard_) hard |= c.measure->property() == terms[i]->property();
      // A linear global term (a load) has no stiffness to move to the diagonal: lifted, its
      // variable would have no curvature at all. It stays in the objective, on x.
      if (!global || terms[i]->law() == energy::LawKind::Linear) {
        direct_mask_ |= 1u << i;
      } else if (!hard) {
        if (split.splits(global)) diad_ = static_cast<int>(lifted_.size());
        lifted_.push_back(global), lifted_mask_ |= 1u << i;
      }
    }
    L_ = static_cast<Index>(lifted_.size());
    dense_ = static_cast<Index>(hard_.size()) + L_;
    if (diad_ < 0) H_ = 0;  // DIAD held hard or absent: nothing to split
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = nx_ + L_ + 2 * H_;
    m = dense_ + H_ + R_;
    nnz_jac = jacobian_entries();
    nnz_h = static_cast<Index>(pattern_.rows.size()) + L_;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    std::fill(xl, xl + n, -2e19);
    std::fill(xu, xu + n, 2e19);
    std::fill(xl + nx_ + L_, xl + n, 0.0);  // p, n ≥ 0
    std::fill(gl, gl + m, 0.0);
    std::fill(gu, gu + m, 0.0);
    return true;
  }
  bool get_starting_point(Index, bool, Number* z, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(x0_.begin(), x0_.end(), z);
    if (H_) split_.start(problem_.geometry_at(x0_, geometry::kAngles), z + nx_ + L_, z + nx_ + L_ + H_);
    for (Index k = 0; k < L_; ++k) z[nx_ + k] = lifted_value(k, z);
    return true;
  }
  bool eval_f(Index, const Number* z, bool, Number& f) override {
    objective(z);
    f = f_;
    return std::isfinite(f_);  // +inf past a limit: Ipopt cuts the step back
  }
  bool eval_grad_f(Index n, const Number* z, bool, Number* g) override {
    objective(z);
    if (!std::isfinite(f_)) return false;
    std::copy(g_.begin(), g_.end(), g);
    for (Index k = 0; k < L_; ++k) g[nx_ + k] = lifted_[k]->law_of_measure(z[nx_ + k]).du;
    std::fill(g + nx_ + L_, g + n, 0.0);
    return true;
  }
  bool eval_g(Index, const Number* z, bool, Index, Number* g) override {
    const std::span<const double> x(z, nx_);
    for (std::size_t k = 0; k < hard_.size(); ++k)
      g[k] = problem_.measure_value(*hard_[k].measure, x) - hard_[k].target;
    for (Index k = 0; k < L_; ++k) g[hard_.size() + k] = lifted_value(k, z) - z[nx_ + k];
    if (H_) split_.row_residuals(geometry(z), p(z), n(z), g + dense_);
    for (Index k = 0; k < R_; ++k) {  // q_kᵀ(x − x0) = 0: the held rigid modes (Problem::hold_rigid_modes)
      const std::vector<double>& q = problem_.held_modes()[k];
      double a = 0;
      for (Index i = 0; i < nx_; ++i) a += q[i] * (z[i] - x0_[i]);
      g[dense_ + H_ + k] = a;
    }
    return true;
  }
  bool eval_jac_g(Index, const Number* z, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    const Index C = static_cast<Index>(hard_.size());
    if (!values) {
      Index e = 0;
      for (Index k = 0; k < dense_; ++k)
        for (Index i = 0; i < nx_; ++i, ++e) rows[e] = k, cols[e] = i;
      for (Index k = 0; k < L_; ++k, ++e) rows[e] = C + k, cols[e] = nx_ + k;
      for (Index k = 0; k < 2 * H_; ++k, ++e) rows[e] = C + diad_, cols[e] = nx_ + L_ + k;
      split_.row_pattern(problem_.mesh(), dense_, nx_ + L_, nx_ + L_ + H_, rows + e, cols + e);
      e += SplitHinges::kRowEntries * H_;
      for (Index k = 0; k < R_; ++k)
        for (Index i = 0; i < nx_; ++i, ++e) rows[e] = dense_ + H_ + k, cols[e] = i;
      return true;
    }
    const std::span<const double> x(z, nx_);
    for (Index k = 0; k < C; ++k)
      problem_.measure_gradient(*hard_[k].measure, x, std::span<double>(values + k * nx_, nx_));
    for (Index k = 0; k < L_; ++k)
      problem_.measure_gradient(lifted_[k]->measure(), x, std::span<double>(values + (C + k) * nx_, nx_));
    for (Index k = 0; k < C + L_; ++k) problem_.project(std::span<double>(values + k * nx_, nx_));
    Number* e = values + dense_ * nx_;
    std::fill(e, e + L_, -1.0);
    if (H_) {
      const std::span<double> diad_row(values + (C + diad_) * nx_, nx_);
      split_.measure_change_gradient(geometry(z), p(z), n(z), diad_row, e + L_, e + L_ + H_);
      split_.row_values(geometry(z), e + L_ + 2 * H_);
    }
    Number* held = e + L_ + 2 * H_ + SplitHinges::kRowEntries * H_;
    for (Index k = 0; k < R_; ++k) std::copy_n(problem_.held_modes()[k].begin(), nx_, held + k * nx_);
    return true;
  }
  bool eval_h(Index, const Number* z, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    const Index nh = static_cast<Index>(pattern_.rows.size());
    if (!values) {
      std::copy(pattern_.rows.begin(), pattern_.rows.end(), rows);
      std::copy(pattern_.cols.begin(), pattern_.cols.end(), cols);
      for (Index k = 0; k < L_; ++k) rows[nh + k] = cols[nh + k] = nx_ + k;
      return true;
    }
    std::fill(values, values + nh, 0.0);
    HessianSink sink(pattern_, values, obj_factor, problem_.normal_frame());
    // The lifted terms add their own sparse curvature (DIAD smoothing) through the same blocks.
    problem_.gauss_newton(std::span<const double>(z, nx_), sink, direct_mask_ | lifted_mask_);
    // and the exact rest where a term states it (vertex bending: without it Ipopt crawled on the
    // fluid vesicle, ‖∇L‖∞ 1e-2 after 150 iterations; docs/results/vesicles.md).
    problem_.curvature(std::span<const double>(z, nx_), sink, direct_mask_);
    for (Index k = 0; k < L_; ++k)
      values[nh + k] = obj_factor * std::max(0.0, lifted_[k]->law_of_measure(z[nx_ + k]).d2u);
    // The exact curvature of the hard A and V constraints, λ_k ∇²c_k (first attempt, see ipopt()).
    // ΔA's (bilayer couple) is left out: it is not needed for convergence here.
    const std::span<const double> x(z, nx_);
    for (std::size_t k = 0; k < (curvature_ ? hard_.size() : 0); ++k) {
      HessianSink constraint(pattern_, values, lambda[k], problem_.normal_frame());
      const geometry::HessianBlock add = [&constraint](int a, int b, const double* m) { constraint.add(a, b, m); };
      const energy::Property p = hard_[k].measure->property();
      if (p == energy::Property::TotalArea) geometry::total_area_hessian(problem_.mesh(), x, add);
      if (p == energy::Property::Volume) geometry::volume_hessian(problem_.mesh(), x, add);
    }
    // Under a normal frame the gradient and Jacobian have no tangential part and the Hessian is
    // projected, so 2 of every vertex's 3 directions would be singular and Ipopt would regularise
    // every direction to get past them. A unit stiffness on exactly those directions,
    // (I − n nᵀ) per vertex, makes the system regular and keeps every step normal (its tangential
    // right-hand side is zero). Along the normals nothing is added: the near-neutral modes that
    // once needed a proximal stiffness there were the rigid motions as the frame makes them, now
    // held as constraints, and without it Newton converges in 2–4 iterations where it took 4–36
    // (docs/results/vesicles.md).
    const std::span<const double> frame = problem_.normal_frame();
    for (std::size_t v = 0; 3 * v < frame.size(); ++v) {
      const double* nv = &frame[3 * v];
      double block[9];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) block[3 * i + j] = (i == j) - nv[i] * nv[j];
      HessianSink(pattern_, values, 1.0).add(static_cast<int>(v), static_cast<int>(v), block);
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (!x_.empty()) {  // the history row carries the whole energy, lifted terms included
      std::vector<double> g;
      const energy::Evaluation e = problem_.evaluate(x_, g);
      // Ipopt's iterates meet A and V only at convergence; one far off them has no finite penalty
      // energy (the pure laws' barriers) and no row.
      if (std::isfinite(e.total)) mon_.record(first_ + iter, mon_.elapsed(), x_, e, g, true);
    }
    if (interrupt_requested())
      r_.stop_reason = "interrupted";
    else if (problem_.evaluations() >= o_.max_evaluations)
      r_.stop_reason = "max_evaluations";
    else if (first_ + iter >= o_.ipopt_max_iterations)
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
    // ‖∇f + Jᵀλ‖∞ over x and s (p, n sit on their bounds, with their own multipliers), and the
    // largest constraint violation, in our own units.
    const Index nnz = jacobian_entries();
    std::vector<double> grad(n), jac(nnz);
    std::vector<Index> rows(nnz), cols(nnz);
    if (!eval_grad_f(n, z, true, grad.data())) {
      r_.gnorm_inf = INFINITY;
      return;
    }
    eval_jac_g(n, z, true, m, 0, rows.data(), cols.data(), nullptr);
    eval_jac_g(n, z, true, m, 0, nullptr, nullptr, jac.data());
    for (Index e = 0; e < nnz; ++e) grad[cols[e]] += lambda[rows[e]] * jac[e];
    grad.resize(nx_ + L_);
    r_.gnorm_inf = inf_norm(grad);
    for (Index k = 0; k < m; ++k) r_.constraint_violation = std::max(r_.constraint_violation, std::abs(g[k]));
    if (H_) kink_residual(z, lambda, grad);
  }
  Index iterations() const { return iterations_; }

 private:
  // The exact energy's residual at a split solution: ∇L with the split taken out again (ΔA′ back to
  // its own l|θ| with sign θ) and, at hinges at the corner, the DIAD subgradient the hinge's
  // multiplier chose, clamped to what the subgradient can supply. U′ is the DIAD row's multiplier,
  // as for every lifted term: U′ at the exact ΔA′(x) differs from it by U″ times the constraint
  // tolerance, and U″ ~ 1e6 ε/µm⁴ turned 4e-8 µm² of it into 3e-4 ε/µm (level 3, ks = 6e3).
  void kink_residual(const Number* z, const Number* lambda, std::vector<double>& grad) {
    const geometry::Geometry& geo = geometry(z);
    const double du = lambda[hard_.size() + diad_];
    std::vector<double> change(nx_, 0.0), dp(H_), dn(H_);
    split_.measure_change_gradient(geo, p(z), n(z), change, dp.data(), dn.data());
    for (Index i = 0; i < nx_; ++i) grad[i] -= du * change[i];
    r_.kink.used = true;
    r_.kink.method = "l1 split";
    r_.kink.corner_hinges = split_.to_exact_residual(geo, std::span<const double>(lambda + dense_, H_), du,
                                                     std::span<double>(grad.data(), nx_));
    r_.kink.subgradient_residual = inf_norm(grad);
  }
  Index jacobian_entries() const { return (dense_ + R_) * nx_ + L_ + 2 * H_ + SplitHinges::kRowEntries * H_; }
  const double* p(const Number* z) const { return z + nx_ + L_; }
  const double* n(const Number* z) const { return z + nx_ + L_ + H_; }
  const geometry::Geometry& geometry(const Number* z) {
    return problem_.geometry_at(std::span<const double>(z, nx_), geometry::kAngles);
  }
  // The lifted measure Q_k(x), with the split's change when it is ΔA′.
  double lifted_value(Index k, const Number* z) {
    const double q = problem_.measure_value(lifted_[k]->measure(), std::span<const double>(z, nx_));
    return k == diad_ && H_ ? q + split_.measure_change(geometry(z), p(z), n(z)) : q;
  }
  void objective(const Number* z) {
    if (have_f_ && std::equal(z, z + nx_, x_.begin()) && std::equal(z + nx_, z + nx_ + L_, s_.begin())) return;
    x_.assign(z, z + nx_);
    s_.assign(z + nx_, z + nx_ + L_);
    f_ = problem_.evaluate(x_, g_, direct_mask_).total;
    for (Index k = 0; k < L_; ++k) f_ += lifted_[k]->law_of_measure(s_[k]).u;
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
  const SplitHinges& split_;
  Index H_;         // split hinges
  bool curvature_;  // the hard constraints' own curvature in the Hessian
  Index first_;     // iterations of an earlier attempt (history rows count on)
  std::vector<Constraint> hard_;
  std::vector<const energy::GlobalTerm*> lifted_;
  Index L_ = 0, dense_ = 0;                     // lifted terms; rows with a dense x part (hard and lifted)
  Index R_;                                     // held rigid modes of a normal frame, rows after the split's
  int diad_ = -1;                               // DIAD's index among the lifted terms when it is split
  unsigned direct_mask_ = 0, lifted_mask_ = 0;  // terms evaluated on x; terms on their lifted variable
  std::vector<double> x_, s_, g_, last_finite_;
  double f_ = 0;
  bool have_f_ = false;
  Index iterations_ = 0;
};

}  // namespace

namespace {

std::string gib_text(double gib) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", gib);
  return text;
}

// Listens to Ipopt's warnings for MUMPS's word that it could not get the memory it asked for: a
// failed allocation under the memory bound shows in Ipopt's status only as a failed step.
class OutOfMemoryJournal final : public Ipopt::Journal {
 public:
  OutOfMemoryJournal() : Journal("rbcshape-memory", Ipopt::J_WARNING) {}
  bool saw() const { return saw_; }

 private:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* text) override { look(text); }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format, va_list ap) override {
    char text[512];
    std::vsnprintf(text, sizeof text, format, ap);
    look(text);
  }
  void FlushBufferImpl() override {}
  void look(const char* text) {
    const std::string t = text;
    saw_ = saw_ || t.find("out of memory") != std::string::npos ||
           t.find("not able to obtain enough memory") != std::string::npos;
  }
  bool saw_ = false;
};

// One Ipopt solve from problem.x(), up to o.ipopt_max_iterations counted from `first`.
Result solve_once(Problem& problem, const Options& o, Monitor& mon, const SplitHinges& split, bool curvature,
                  Index first) {
  Result r;
  r.constrained = true;
  // Unknown until Ipopt hands back its end (finalize_solution): a solve that fails before then,
  // as under the memory bound, must not pass the stopping rule on the defaults.
  r.gnorm_inf = INFINITY;
  const std::vector<double> x0 = problem.x();
  Ipopt::SmartPtr<MembraneNlp> nlp = new MembraneNlp(problem, o, mon, r, split, curvature, first);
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
  app->Options()->SetIntegerValue("max_iter", static_cast<int>(o.ipopt_max_iterations - first));  // ≤ 1e9 by its range
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (split.size()) {
    // The split variables start on their bounds (p or n = 0): pushed in by 1e-2 (Ipopt's default)
    // they would bend every split hinge by a hundredth of a radian; and a small first barrier
    // keeps the rest of them near zero on a warm start.
    app->Options()->SetNumericValue("bound_push", 1e-8);
    app->Options()->SetNumericValue("bound_frac", 1e-8);
    app->Options()->SetNumericValue("mu_init", 1e-6);
  }
  const Ipopt::SmartPtr<OutOfMemoryJournal> memory_journal = new OutOfMemoryJournal;
  app->Jnlst()->AddJournal(Ipopt::GetRawPtr(memory_journal));
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.stop_reason = "solver_error";
    r.message = "Ipopt failed to initialise";
    r.x = x0;
    return r;
  }
  const double budget = o.ipopt_memory < 0 ? 0.75 * memory::available_gib() : o.ipopt_memory;
  double limit = 0;
  Ipopt::ApplicationReturnStatus status;
  {
    const memory::GrowthBound bound(budget);
    limit = bound.limit_gib();
    status = app->OptimizeTNLP(nlp);
  }
  if (r.x.empty()) {  // no end from Ipopt: nothing was held, and the start's own residual is reported
    r.x = x0;
    r.constrained = false;
    r.constraint_violation = INFINITY;
  }
  r.iterations = nlp->iterations();
  const bool out_of_memory = memory_journal->saw() || status == Ipopt::Insufficient_Memory;
  // One stopping rule for every solver: our own ‖∇L‖∞ ≤ gtol with the constraints met, whatever
  // Ipopt's status says (it also stops at "acceptable" points); with split hinges, on the exact
  // energy with the subgradient at the corner.
  const double residual = r.kink.used ? r.kink.subgradient_residual : r.gnorm_inf;
  if (r.stop_reason.empty() && residual <= o.gtol && r.constraint_violation <= 1e-8) {
    r.converged = true;
    r.stop_reason = "gradient";
  } else if (r.stop_reason.empty()) {
    r.stop_reason = out_of_memory ? "memory_bound" : "solver_error";
  }
  r.message = "Ipopt status " + std::to_string(static_cast<int>(status)) + "; constraint violation " +
              std::to_string(r.constraint_violation);
  if (out_of_memory)
    r.message += "; Ipopt ran out of memory" +
                 (limit > 0 ? " within the bound of " + gib_text(limit) + " GiB of address space (solver.ipopt_memory)"
                            : std::string());
  return r;
}

}  // namespace

std::vector<energy::Property> held_measures(const Options& o) {
  std::vector<energy::Property> held = {energy::Property::TotalArea, energy::Property::Volume};
  if (o.constrain_delta_a) held.push_back(energy::Property::Ddad);
  return held;
}

Result ipopt(Problem& problem, const Options& o, Monitor& mon) {
  const std::vector<double> x0 = problem.x();
  const energy::GlobalTerm* diad = o.kink_continuation ? exact_diad(problem.model()) : nullptr;
  const SplitHinges split(diad, problem.geometry_at(x0, geometry::kAngles), problem.params().D0);
  // Two attempts. The A and V constraints' own curvature λ∇²c went into the Hessian for vesicle
  // scenes, which without it ended at "acceptable" (‖∇L‖∞ ~ 1e-3) when it was introduced; with it,
  // every converged run of the extremes matrix but one needs ≤ 139 iterations. But λ∇²c is
  // indefinite, and where the volume multiplier is large (stiff bending, kb = 384 ε) Ipopt's inertia
  // correction then shrinks every step: 1000 iterations at ‖∇L‖∞ ~ 0.03 ε/µm, where without it the
  // same start converges in 15; the level-3 vesicle without skeleton (nonlinear) stops at
  // "acceptable" with it and converges without it (383 iterations; the classic one both ways). So
  // the first attempt, with the curvature, gets 150 iterations; if it does not converge, the second
  // starts again from the same point without it, for the rest of the budget.
  constexpr long kCurvedIterations = 150;
  Options first = o;
  first.ipopt_max_iterations = std::min(o.ipopt_max_iterations, kCurvedIterations);
  Result r = solve_once(problem, first, mon, split, true, 0);
  // A failed allocation is retried too: the Hessian without the curvature may factor in less.
  if (!r.converged &&
      (r.stop_reason == "solver_error" || r.stop_reason == "memory_bound" || r.stop_reason == "max_iterations") &&
      r.iterations < o.ipopt_max_iterations) {
    const Result curved = r;
    const long used = r.iterations;
    problem.set_x(x0);
    r = solve_once(problem, o, mon, split, false, static_cast<Index>(used));
    const long total = used + r.iterations;
    const std::string without = r.message + " (" + r.stop_reason + ")";
    // Unconverged both times, the first attempt's end is reported: without the curvature Ipopt can
    // leave the constraint surface far behind (E IV, nonlinear: V past its limit).
    if (!r.converged) r = curved;
    r.iterations = total;
    r.message = "with the constraint curvature: " + curved.message + " after " + std::to_string(used) +
                " iterations; without it: " + without + (r.converged ? "" : "; the first attempt's end reported");
  }
  if (split.size()) {
    char detail[160];
    std::snprintf(detail, sizeof detail, "; |θ| split at every hinge (ΔA′ pushed down); %zu at the corner at the end",
                  r.kink.corner_hinges.size());
    r.message += detail;
  }
  return r;
}

}  // namespace rbc::solver
