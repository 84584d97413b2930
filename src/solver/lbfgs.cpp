#include "solver/lbfgs.h"

#include <cmath>
#include <deque>

#include "mesh/mesh_quality.h"
#include "solver/preconditioner.h"
#include "solver/rebuild_rule.h"
#include "util/lanes.h"

namespace rbc::solver {
namespace {

// v += c·u, then returns w·v (in four partial sums, as dot): one pass over v where an axpy and the
// next dot product took two. The four sums are two pairs of SIMD lanes (util/lanes.h): left to
// the vectoriser, the same loop came out as shuffles and spills, and the two-loop recursion, which
// streams the whole history at every iteration, spent 5-6 % of a level-4 run here.
double axpy_dot(double c, const std::vector<double>& u, std::vector<double>& v, const std::vector<double>& w) {
  const std::size_t n = v.size();
  const Lanes cc = {c, c};
  Lanes s01 = {0, 0}, s23 = {0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Lanes* vi = lanes(&v[i]);
    const Lanes *ui = lanes(&u[i]), *wi = lanes(&w[i]);
    const Lanes v01 = vi[0] + cc * ui[0], v23 = vi[1] + cc * ui[1];
    vi[0] = v01, vi[1] = v23;
    s01 += wi[0] * v01, s23 += wi[1] * v23;
  }
  double s[4] = {s01[0], s01[1], s23[0], s23[1]};
  for (; i < n; ++i) {
    v[i] += c * u[i];
    s[0] += w[i] * v[i];
  }
  return (s[0] + s[1]) + (s[2] + s[3]);
}

struct Pair {
  std::vector<double> s, y;
  double rho;
};

// d = −H g by the two-loop recursion with H0 = P⁻¹, each axpy fused with the next dot product.
void direction(const std::deque<Pair>& mem, const Preconditioner& P, const std::vector<double>& g,
               std::vector<double>& d) {
  const std::size_t m = mem.size();
  std::vector<double> q = g, r;
  std::vector<double> alpha(m);
  if (m > 0) alpha[m - 1] = mem[m - 1].rho * dot(mem[m - 1].s, q);
  for (std::size_t k = m - 1; m > 0 && k-- > 0;)  // q −= α_{k+1} y_{k+1}; α_k = ρ_k s_k·q
    alpha[k] = mem[k].rho * axpy_dot(-alpha[k + 1], mem[k + 1].y, q, mem[k].s);
  if (m > 0)
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= alpha[0] * mem[0].y[i];
  P.apply(q, r);
  double beta = m > 0 ? mem[0].rho * dot(mem[0].y, r) : 0;
  for (std::size_t k = 0; k + 1 < m; ++k)  // r += (α_k − β_k) s_k; β_{k+1} = ρ_{k+1} y_{k+1}·r
    beta = mem[k + 1].rho * axpy_dot(alpha[k] - beta, mem[k].s, r, mem[k + 1].y);
  if (m > 0)
    for (std::size_t i = 0; i < r.size(); ++i) r[i] += mem[m - 1].s[i] * (alpha[m - 1] - beta);
  d.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) d[i] = -r[i];
}

// What most likely holds a stalled run, from the state it stalled in: collapsing triangles
// (a membrane without in-plane stiffness), hinges at the DIAD |θ| kink (only with DIAD on), or
// neither. Terms that are off are never named.
std::string stall_cause(Problem& problem, const std::vector<double>& x) {
  const mesh::MeshQuality q = mesh::mesh_quality(problem.mesh(), x);
  if (q.min_angle < 5)
    return "triangles collapsing (smallest angle " + std::to_string(q.min_angle) + " degrees at face " +
           std::to_string(q.worst_face) +
           "): nothing holds the vertices in the surface; solver.regularise = \"on\" keeps the mesh regular";
  if (problem.params().on(energy::Property::Diad) &&
      geometry::flat_hinges(problem.geometry_at(x, geometry::kAngles)) > 0)
    return "a non-smooth trap at the DIAD |θ| kink (see pinned_edges; try solver.preconditioner = \"full\" or "
           "model.diad_smoothing)";
  return "slow progress (smallest triangle angle " + std::to_string(q.min_angle) +
         " degrees; try solver.preconditioner = \"full\")";
}

}  // namespace

Result lbfgs(Problem& problem, const Options& o, const Hooks& hooks, Monitor& mon) {
  constexpr double c1 = 1e-4, c2 = 0.9;
  Result r;
  std::vector<double> x = problem.x(), g, xn, gn, d;
  long iter = 0;
  if (const Checkpoint* c = hooks.resume) {  // x and the count; the curvature memory starts empty
    x = c->x, iter = c->iteration;
    problem.add_evaluations(c->evaluations);
  }
  energy::Evaluation e = problem.evaluate(x, g);
  Preconditioner P(problem, o.sigma, o.preconditioner);
  r.preconditioner = P.kind();
  P.rebuild(x);
  r.factorizations = 1;
  // No step moves a vertex by more than half a mean edge: far from equilibrium the Gauss–Newton
  // model (positive definite) can promise steps the true, buckling energy does not honour.
  const double lbar = problem.mean_length(x), max_step = 0.5 * lbar;
  RebuildRule rebuild_due(o, lbar, P.kind());
  double step_cap = max_step;
  bool restarted = false;  // the line search of this iteration already failed once
  std::deque<Pair> mem;
  auto state = [&] { return Checkpoint{"lbfgs", iter, problem.evaluations(), 0, 0, 0, 0, x, {}, r.x_previous, {}}; };
  // Stall: U falls by less than 1e-5 (relative to the membrane's energy, not a load's) over 200
  // iterations while ‖∇U‖∞ stays above 1000·gtol and does not fall tenfold: the signature of the
  // non-smooth |θ| trap of the DIAD term (docs/model.md §6), where the gradient stays at ~100 ε/µm.
  // A run that converges, even slowly, has ‖∇U‖∞ below 1 by then; one that starts next to its
  // minimum (a kink stage) has little energy left to lose but a falling gradient.
  const int kStallIterations = o.stall_iterations;
  double window_start = e.total, window_gradient = inf_norm(g);
  const long first = iter;  // a resumed run (or a kink stage) judges progress from its own start
  if (!hooks.resume) mon.record(iter, mon.elapsed(), x, e, g, true);  // a resumed run's first row is already written
  while (true) {
    if (mon.done(g, r)) break;
    if (kStallIterations > 0 && iter > first && iter % kStallIterations == 0 && !restarted) {
      const double gnorm = inf_norm(g);
      if (window_start - e.total < 1e-5 * problem.membrane_energy(e) && gnorm > 1000 * o.gtol &&
          gnorm > 0.1 * window_gradient) {
        r.stop_reason = "stalled";
        r.message = "energy fell by less than 1e-5 (relative) in " + std::to_string(kStallIterations) +
                    " iterations with |g|inf above 1000 gtol: " + stall_cause(problem, x);
        break;
      }
      window_start = e.total, window_gradient = gnorm;
    }
    // A fluid membrane's triangles may collapse (nothing in its energy holds them): the
    // regulariser (regularisation.h) wants the iterate back before they do.
    if (o.min_angle_floor > 0 && iter > first && iter % 10 == 0 &&
        mesh::mesh_quality(problem.mesh(), x).min_angle < o.min_angle_floor) {
      r.stop_reason = "mesh_quality";
      break;
    }
    if (rebuild_due.due(iter, P, x)) {
      P.rebuild(x);
      ++r.factorizations;
    }
    // Under a normal frame the step is projected too: the L-BFGS update of H0 = Π P⁻¹ Π (Π the
    // projection), since g and every pair already lie in its range.
    direction(mem, P, g, d);
    problem.project(d);
    double gd = dot(g, d);
    if (!(gd < 0)) {  // not a descent direction: forget the curvature pairs
      mem.clear();
      direction(mem, P, g, d);
      problem.project(d);
      gd = dot(g, d);
    }
    // Weak-Wolfe bracketing line search; an approximate-Wolfe step is accepted when the change
    // in f is at round-off, where Armijo can no longer be decided (src/solver/README.md).
    // A term may bound how far a vertex moves in one step (self-avoidance: no pair may cross
    // within it); a step at that bound that still wants to be longer is taken as it is.
    const double a_max = problem.longest_step(x, d);
    double lo = 0, hi = INFINITY, a = std::min({1.0, step_cap / std::max(inf_norm(d), 1e-300), a_max});
    bool accepted = false;
    energy::Evaluation en;
    for (int ls = 0; ls < 40 && !accepted; ++ls) {
      xn.resize(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) xn[i] = x[i] + a * d[i];
      en = problem.evaluate(xn, gn);
      const double gnd = dot(gn, d);
      const bool round_off = std::abs(en.total - e.total) <= 1e-12 * std::abs(e.total);
      if (std::isfinite(en.total) && round_off && gnd >= c2 * gd && gnd <= (2 * c1 - 1) * gd) accepted = true;
      // A step into an element's barrier is too long even where the continued laws stay finite
      // (they are so only that the search can bracket): every accepted iterate is inside every limit.
      // Only an element on its law's continuation can be past a limit, so only then are the limits
      // checked (checked every time, they were 5 % of the level-4 solve).
      else if (!std::isfinite(en.total) || en.total > e.total + c1 * a * gd ||
               (en.continued && problem.worst_limit(xn).fraction >= 1))
        hi = a;
      else if (gnd < c2 * gd && a < a_max)
        lo = a;
      else
        accepted = true;
      if (!accepted) a = std::isfinite(hi) ? 0.5 * (lo + hi) : std::min(2 * a, a_max);
    }
    if (!accepted && !restarted && o.line_search_restart) {
      // Against a barrier the curvature pairs and the preconditioner describe the energy away
      // from it: start afresh from the last accepted point with both renewed and the first step
      // capped by the margin left to the nearest limit, once, before giving up.
      restarted = true;
      ++r.line_search_restarts;
      mem.clear();
      P.rebuild(x);
      ++r.factorizations;
      step_cap = max_step * std::max(1 - problem.worst_limit(x).fraction, 0.01);
      continue;
    }
    if (!accepted) {
      r.stop_reason = "line_search";
      r.message =
          "no step satisfied the Wolfe conditions in 40 trials, nor after a restart with a fresh "
          "preconditioner and a step capped by the limit margin: " +
          stall_cause(problem, x);
      break;
    }
    Pair p{std::vector<double>(x.size()), std::vector<double>(x.size()), 0};
    for (std::size_t i = 0; i < x.size(); ++i) p.s[i] = xn[i] - x[i], p.y[i] = gn[i] - g[i];
    const double sy = dot(p.s, p.y);
    if (sy > 1e-16 * std::sqrt(dot(p.s, p.s) * dot(p.y, p.y))) {
      p.rho = 1 / sy;
      mem.push_back(std::move(p));
      if (static_cast<int>(mem.size()) > o.memory) mem.pop_front();
    }
    restarted = false, step_cap = max_step;
    r.x_previous = x;
    x.swap(xn);
    g.swap(gn);
    e = en;
    ++iter;
    mon.record(iter, mon.elapsed(), x, e, g);
    if (hooks.checkpoint && o.checkpoint_every > 0 && iter % o.checkpoint_every == 0) hooks.checkpoint(state());
  }
  mon.record(iter, mon.elapsed(), x, e, g, true);
  r.final_state = state();
  r.x = x;
  r.iterations = iter;
  return r;
}

}  // namespace rbc::solver
