#include "solver/target_staging.h"

#include <algorithm>
#include <cmath>

#include "solver/lbfgs.h"

namespace rbc::solver {
namespace {

constexpr double kVolumeStep = 1.15;    // largest volume change per stage
constexpr double kAdeStep = 1.25;       // largest ΔA0 or ΔA0′ change per stage
constexpr double kStageGradient = 0.1;  // ε/µm: intermediate stages only steer the path
constexpr double kNearReference = 0.5;  // in mean reference edges

// The start's own values of the staged measures.
struct Measures {
  double volume, delta_a, delta_a_prime;
};

Measures measures(Problem& problem, const std::vector<double>& x) {
  const geometry::Geometry& g = problem.geometry_at(x, geometry::kAngles | geometry::kVolume);
  const auto& p = problem.params();
  return {g.volume(), g.delta_a(p.D0), g.delta_a_prime(p.D0, p.diad_smoothing)};
}

// Largest vertex distance between x and the reference after matching centroids, in mean
// reference edge lengths.
double distance_from_reference(Problem& problem, const std::vector<double>& x) {
  const std::vector<double>& r = problem.model().reference();
  const int n = problem.mesh().num_vertices();
  double shift[3] = {0, 0, 0};
  for (int v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) shift[k] += (x[3 * v + k] - r[3 * v + k]) / n;
  double worst = 0;
  for (int v = 0; v < n; ++v) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(x[3 * v + k] - r[3 * v + k] - shift[k], 2);
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst / problem.mean_length(r);
}

// Stages needed to go from a to b in steps of at most `step` (a ratio): geometric when both are
// positive, else linear in steps of (step − 1)·max(|a|, |b|) (a classic ADE target may be ≤ 0).
int stages_between(double a, double b, double step) {
  if (a > 0 && b > 0) return static_cast<int>(std::ceil(std::abs(std::log(b / a)) / std::log(step) - 1e-9));
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale > 0 ? static_cast<int>(std::ceil(std::abs(b - a) / ((step - 1) * scale) - 1e-9)) : 0;
}

double between(double a, double b, double t) {
  return a > 0 && b > 0 ? a * std::pow(b / a, t) : a + (b - a) * t;
}

bool active(const Problem& problem, energy::Property p) {
  return problem.params().on(p);
}

// The targets at fraction t of the way from the start's measures to the scene's.
energy::ModelParams stage_params(const Problem& problem, const Measures& start, double t) {
  energy::ModelParams p = problem.params();
  if (active(problem, energy::Property::Volume)) p.V0 = between(start.volume, p.V0, t);
  if (active(problem, energy::Property::Ddad)) p.dA0 = between(start.delta_a, p.dA0, t);
  if (active(problem, energy::Property::Diad)) p.dA0_prime = between(start.delta_a_prime, p.dA0_prime, t);
  return p;
}

}  // namespace

int target_stages(Problem& problem, const Options& o) {
  if (o.target_stages >= 0) return o.target_stages;
  const bool near = distance_from_reference(problem, problem.x()) <= kNearReference;
  if (near && problem.model().with_continuation(false).evaluate(problem.x()).feasible) return 0;
  return stages_needed(problem, problem.x());
}

int stages_needed(Problem& problem, const std::vector<double>& x0) {
  const Measures m = measures(problem, x0);
  const auto& p = problem.params();
  int stages = 0;
  if (active(problem, energy::Property::Volume)) stages = stages_between(m.volume, p.V0, kVolumeStep);
  if (active(problem, energy::Property::Ddad)) stages = std::max(stages, stages_between(m.delta_a, p.dA0, kAdeStep));
  if (active(problem, energy::Property::Diad))
    stages = std::max(stages, stages_between(m.delta_a_prime, p.dA0_prime, kAdeStep));
  return stages > 1 ? stages : 0;
}

bool stages_targets(const Options& o) {
  return o.method == Method::Lbfgs || o.method == Method::Newton || (o.method == Method::Ipopt && o.ipopt_warm_start);
}

std::optional<energy::ModelParams> first_stage(Problem& problem, const Options& o) {
  const int stages = stages_targets(o) ? target_stages(problem, o) : 0;
  if (stages <= 1) return std::nullopt;
  return stage_params(problem, measures(problem, problem.x()), 1.0 / stages);
}

std::vector<double> approach_targets(Problem& problem, const std::vector<double>& x0, const Options& o, int stages,
                                     const Progress& progress, std::string& note) {
  std::vector<double> x = x0;
  const Measures start = measures(problem, x0);
  Options loose = o;
  loose.gtol = std::max(o.gtol, kStageGradient);
  long evaluations = 0;
  for (int k = 1; k < stages; ++k) {
    // The stages share the run's evaluation budget; what they leave is the last stage's.
    loose.max_evaluations = o.max_evaluations - problem.evaluations() - evaluations;
    if (loose.max_evaluations <= 0) break;
    energy::Model stage_model =
        problem.model().with_params(stage_params(problem, start, static_cast<double>(k) / stages));
    Problem stage(stage_model, x);
    Monitor m(stage, loose, progress);
    const Result r = lbfgs(stage, loose, {}, m);
    x = r.x;
    evaluations += stage.evaluations();
    if (r.stop_reason == "interrupted") break;
  }
  problem.add_evaluations(evaluations);
  note = "targets reached in " + std::to_string(stages) + " stages from V = " + std::to_string(start.volume) +
         ", ΔA = " + std::to_string(start.delta_a) + ", ΔA′ = " + std::to_string(start.delta_a_prime) + " (" +
         std::to_string(evaluations) + " evaluations before the last); ";
  return x;
}

}  // namespace rbc::solver
