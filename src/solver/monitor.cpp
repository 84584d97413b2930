#include "solver/monitor.h"

#include <algorithm>
#include <cmath>

#include "analysis/shape_measures.h"
#include "util/interrupt.h"
#include "util/lanes.h"

namespace rbc::solver {

double inf_norm(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double largest_displacement(const std::vector<double>& d) {
  double m = 0;
  for (std::size_t i = 0; i + 2 < d.size(); i += 3)
    m = std::max(m, d[i] * d[i] + d[i + 1] * d[i + 1] + d[i + 2] * d[i + 2]);
  return std::sqrt(m);
}

// Four partial sums, as two pairs of SIMD lanes (util/lanes.h).
double dot(const double* a, const double* b, std::size_t n) {
  Lanes s01 = {0, 0}, s23 = {0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const Lanes *ai = lanes(&a[i]), *bi = lanes(&b[i]);
    s01 += ai[0] * bi[0], s23 += ai[1] * bi[1];
  }
  double s[4] = {s01[0], s01[1], s23[0], s23[1]};
  for (; i < n; ++i) s[0] += a[i] * b[i];
  return (s[0] + s[1]) + (s[2] + s[3]);
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return dot(a.data(), b.data(), a.size());
}

Monitor::Monitor(Problem& problem, const Options& options, const Progress& progress)
    : problem_(problem), options_(options), progress_(progress), gtol_(options.gtol) {}

double Monitor::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

HistoryRow Monitor::row(long iteration, double time, const std::vector<double>& x, const energy::Evaluation& e,
                        const std::vector<double>& g) {
  // Every solver records right after evaluating x, so the model's geometry is usually current.
  const geometry::Geometry& geom_now = problem_.geometry_at(x, geometry::kAngles | geometry::kVolume);
  HistoryRow r;
  r.iteration = iteration;
  r.evaluations = problem_.evaluations();
  r.time = time;
  r.energy = e.total;
  r.per_term.assign(e.per_term.begin(), e.per_term.begin() + problem_.model().terms().size());
  r.gnorm_inf = inf_norm(g);
  r.area = geom_now.total_area();
  r.volume = geom_now.volume();
  const auto& p = problem_.params();
  const geometry::Geometry::EdgeSums sums = geom_now.edge_sums(p.D0, p.diad_smoothing);
  const int ne = problem_.mesh().num_edges();
  r.delta_a = sums.delta_a;
  r.delta_a_prime = sums.delta_a_prime;
  r.mean_curvature = sums.curvature / ne;
  r.mean_length = sums.length / ne;
  r.mean_area = r.area / problem_.mesh().num_faces();
  r.asphericity = analysis::asphericity(x);
  return r;
}

void Monitor::record(long iteration, double time, const std::vector<double>& x, const energy::Evaluation& e,
                     const std::vector<double>& g, bool force) {
  if (!force && iteration % options_.record_every() != 0) return;
  if (iteration == last_recorded_) return;
  last_recorded_ = iteration;
  history_.push_back(row(iteration, time, x, e, g));
  if (progress_) progress_(history_.back());
}

bool Monitor::must_stop(Result& r) const {
  if (interrupt_requested())
    r.stop_reason = "interrupted";
  else if (problem_.evaluations() >= options_.max_evaluations)
    r.stop_reason = "max_evaluations";
  else
    return false;
  return true;
}

bool Monitor::done(const std::vector<double>& g, Result& r) const {
  if (inf_norm(g) <= gtol_) {
    r.converged = true;
    r.stop_reason = "gradient";
    return true;
  }
  return must_stop(r);
}

void Monitor::finish(Result& r) {
  std::vector<double> g;
  const energy::Evaluation e = problem_.evaluate(r.x, g);
  r.energy = e.total;
  r.per_term.assign(e.per_term.begin(), e.per_term.begin() + problem_.model().terms().size());
  if (!r.constrained) r.gnorm_inf = inf_norm(g);  // constrained: the Lagrangian's, set by the solver
  r.evaluations = problem_.evaluations();
  r.wall_time = elapsed();
  if (!std::isfinite(r.energy) || !std::isfinite(r.gnorm_inf)) {
    r.converged = false;
    r.stop_reason = "non_finite";
  }
  // docs/model.md §8: relative changes of the globals (A, V, ΔA, ΔA′) and local averages (l̄, ā, m̄).
  if (!r.x_previous.empty()) {
    const HistoryRow a = row(0, 0, r.x_previous, e, g), b = row(0, 0, r.x, e, g);
    auto rel = [](double p, double q) { return std::abs(q - p) / std::max(std::abs(p), 1e-300); };
    r.e_global = std::max({rel(a.area, b.area), rel(a.volume, b.volume), rel(a.delta_a, b.delta_a),
                           rel(a.delta_a_prime, b.delta_a_prime)});
    r.e_local = std::max(
        {rel(a.mean_length, b.mean_length), rel(a.mean_area, b.mean_area), rel(a.mean_curvature, b.mean_curvature)});
  }
  const Problem::WorstLimit w = problem_.worst_limit(r.x);
  r.worst_limit_fraction = w.fraction;
  r.worst_limit_term = w.term;
  r.history = std::move(history_);
  problem_.set_x(r.x);
}

}  // namespace rbc::solver
