#include "solver/deflation.h"

#include <algorithm>
#include <cmath>

#include "solver/lbfgs.h"

namespace rbc::solver {
namespace {

constexpr double kStageRatio = 1.15;    // largest volume change per stage
constexpr double kStageGradient = 0.1;  // ε/µm: intermediate stages only steer the path
constexpr double kNearReference = 0.5;  // in mean reference edges

double volume(const energy::Model& model, const std::vector<double>& x) {
  geometry::Geometry g(model.mesh());
  g.update(x, geometry::kVolume);
  return g.volume();
}

// Largest vertex distance between x and the reference after matching centroids, in mean
// reference edge lengths.
double distance_from_reference(const energy::Model& model, const std::vector<double>& x) {
  const std::vector<double>& r = model.reference();
  const int n = model.mesh().num_vertices();
  double shift[3] = {0, 0, 0};
  for (int v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) shift[k] += (x[3 * v + k] - r[3 * v + k]) / n;
  double worst = 0;
  for (int v = 0; v < n; ++v) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(x[3 * v + k] - r[3 * v + k] - shift[k], 2);
    worst = std::max(worst, std::sqrt(d2));
  }
  geometry::Geometry g(model.mesh());
  g.update(r, geometry::kLengths);
  return worst / g.mean_length();
}

}  // namespace

int deflation_stages(const energy::Model& model, const std::vector<double>& x0, const Options& o) {
  if (o.deflation_stages >= 0) return o.deflation_stages;
  if (distance_from_reference(model, x0) <= kNearReference) return 0;
  const double change = std::abs(std::log(volume(model, x0) / model.params().V0));
  const int stages = static_cast<int>(std::ceil(change / std::log(kStageRatio)));
  return stages > 1 ? stages : 0;
}

std::vector<double> deflate(const energy::Model& model, const std::vector<double>& x0, const Options& o, int stages,
                            const Progress& progress, Monitor& mon, std::string& note) {
  std::vector<double> x = x0;
  const double v_start = volume(model, x0), v_end = model.params().V0;
  Options loose = o;
  loose.gtol = std::max(o.gtol, kStageGradient);
  long evaluations = 0;
  for (int k = 1; k < stages; ++k) {
    energy::ModelParams p = model.params();
    p.V0 = v_start * std::pow(v_end / v_start, static_cast<double>(k) / stages);
    energy::Model stage = model.with_params(p);
    Monitor m(stage, loose, progress);
    const Result r = lbfgs(stage, x, loose, m);
    x = r.x;
    evaluations += m.evaluations();
    if (r.stop_reason == "interrupted") break;
  }
  mon.add_evaluations(evaluations);
  note = "volume reached in " + std::to_string(stages) + " stages from V = " + std::to_string(v_start) + " (" +
         std::to_string(evaluations) + " evaluations before the last); ";
  return x;
}

}  // namespace rbc::solver
