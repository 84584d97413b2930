#include "solver/kink_continuation.h"

#include <cmath>
#include <cstdio>

#include "energy/measures.h"
#include "solver/lbfgs.h"

namespace rbc::solver {
namespace {

using geometry::kCornerAngle;
constexpr double kFinest = 1e-7;  // rad: the last stage's width (≤ kCornerAngle: every smoothed hinge is a corner one)

}  // namespace

const energy::GlobalTerm* exact_diad(const energy::Model& m) {
  for (const auto& t : m.terms())
    if (const energy::GlobalTerm* g = t->global(); g && g->kink_width() == 0) return g;
  return nullptr;
}

bool stopped_at_kink(Problem& problem, const Options& o, const Result& r) {
  if (!o.kink_continuation) return false;
  if (r.stop_reason != "stalled" && r.stop_reason != "line_search") return false;
  if (!exact_diad(problem.model())) return false;
  return geometry::flat_hinges(problem.geometry_at(r.x, geometry::kAngles)) > 0;
}

KinkStop kink_residual(Problem& problem, const std::vector<double>& x, double smoothing) {
  KinkStop k;
  std::vector<double> g;
  problem.evaluate(x, g);
  const energy::GlobalTerm* diad = exact_diad(problem.model());
  const geometry::Geometry& geo = problem.geometry_at(x, geometry::kAngles);
  geometry::Adjoint adj;
  adj.reset(problem.mesh());
  const double D0 = problem.params().D0;
  const double du = diad ? diad->law_of_measure(diad->measure().value(geo)).du : 0;
  const energy::DiadMeasure exact{D0, 0}, local{D0, 0, smoothing};
  for (int j = 0; j < problem.mesh().num_edges(); ++j) {
    const double t = geo.angle(j);
    if (std::abs(t) >= kCornerAngle) continue;
    k.corner_hinges.push_back(j);
    // Replace the exact term's sign(θ_j) by the subgradient the smoothed stationarity chose.
    adj.dtheta[j] = du * D0 * geo.length(j) * (local.sign(t) - exact.sign(t));
  }
  geo.backprop(adj, g);
  k.subgradient_residual = inf_norm(g);
  return k;
}

Result continue_through_kink(Problem& problem, const Options& o, const Hooks& outer, Monitor& mon,
                             const Result& stalled) {
  energy::ModelParams p = problem.params();
  // The smoothed |θ| has curvature 1/w across each corner hinge, in one direction: only the full
  // Gauss–Newton preconditioner (which carries it) keeps the narrow stages well conditioned.
  Options staged = o;
  staged.preconditioner = PreconditionerKind::Full;
  staged.stall_iterations = 1000;  // a stage starts next to its minimum: judge progress over longer
  const long before = problem.evaluations();
  energy::Model& exact = problem.model();
  Result r = stalled, best;
  std::vector<double> smoothing;
  for (double w = 1e-3; w >= kFinest * 0.999; w *= 0.1) {
    // Once every smoothed hinge is a corner hinge (w ≤ 1e-5) a stage may end the continuation: it
    // is run to gtol/2, so that its residual, corrected to the exact law away from the corner,
    // still meets gtol. The wider stages only steer, to gtol.
    const bool judged = w <= kCornerAngle * 1.001;
    mon.set_gtol(judged ? 0.5 * o.gtol : o.gtol);
    p.diad_corner = w;
    energy::Model smoothed = exact.with_params(p);
    problem.swap_model(smoothed);
    smoothing.push_back(w);
    // Each stage continues the iteration count; the curvature memory starts afresh (the energy changed).
    Checkpoint from{"lbfgs", r.iterations, 0, 0, 0, 0, 0, r.x, {}, r.x_previous, {}};
    Hooks hooks;
    hooks.checkpoint = outer.checkpoint;  // a resumed run stalls again and comes back here
    hooks.resume = &from;
    const int factorizations = r.factorizations;
    r = lbfgs(problem, staged, hooks, mon);
    r.factorizations += factorizations;
    problem.swap_model(exact);
    const bool stage_converged = r.converged;
    r.converged = false;  // decided on the exact energy
    if (!stage_converged) break;
    if (!judged) continue;
    r.kink = kink_residual(problem, r.x, w);
    if (best.kink.smoothing.empty() || r.kink.subgradient_residual < best.kink.subgradient_residual) {
      best = r;
      best.kink.smoothing = smoothing;
    }
    if (r.kink.subgradient_residual <= o.gtol) break;
  }
  mon.set_gtol(o.gtol);
  // The state with the smallest residual (a narrower stage that stalled does not replace it).
  if (!best.kink.smoothing.empty()) r = best;
  if (r.kink.smoothing.empty()) r.kink = kink_residual(problem, r.x, smoothing.back()), r.kink.smoothing = smoothing;
  r.kink.used = true;
  r.kink.method = "corner smoothing";
  r.kink.evaluations = problem.evaluations() - before;
  if (r.kink.subgradient_residual <= o.gtol) {
    r.converged = true;
    r.stop_reason = "gradient";
  } else if (r.stop_reason == "gradient") {
    r.stop_reason = "kink_residual";
  }
  char detail[200];
  std::snprintf(detail, sizeof detail,
                "stopped at the |θ| kink (%s after %ld evaluations, %zu hinges at θ = 0); corner smoothing 1e-3 … "
                "%.0e rad in %ld evaluations; subgradient residual %.3e ε/µm",
                stalled.stop_reason.c_str(), before, r.kink.corner_hinges.size(), smoothing.back(), r.kink.evaluations,
                r.kink.subgradient_residual);
  r.message = detail + (r.message.empty() ? "" : "; " + r.message);
  return r;
}

}  // namespace rbc::solver
