#include "energy/model.h"

#include <algorithm>
#include <stdexcept>

#include "util/error.h"

namespace rbc::energy {

Model::Model(const mesh::TriMesh& mesh, std::span<const double> reference_x, const ModelParams& p, bool continued)
    : mesh_(mesh),
      reference_(reference_x.begin(), reference_x.end()),
      params_(with_element_sizes(p, mesh.num_faces())),
      continued_(continued),
      geom_(mesh) {
  const auto issues = validate(params_);
  if (!issues.empty()) throw InputError(issues.front().key + ": " + issues.front().message);
  geometry::Geometry ref(mesh);
  ref.update(reference_x, geometry::kAngles | geometry::kVolume);
  for (const PropertyInfo& i : properties())
    if (auto t = make_term(i.property, params_, ref, continued)) {
      needs_ |= t->needs();
      terms_.push_back(std::move(t));
    }
  adj_.reset(mesh, needs_);
}

Evaluation Model::evaluate(std::span<const double> x, std::span<double> grad, int only_term) {
  if (only_term >= static_cast<int>(terms_.size())) throw std::out_of_range("no such term");
  return evaluate_masked(x, grad, only_term >= 0 ? 1u << only_term : ~0u);
}

Evaluation Model::evaluate_masked(std::span<const double> x, std::span<double> grad, unsigned mask) {
  Evaluation out;
  unsigned needs = 0;
  for (std::size_t i = 0; i < terms_.size(); ++i)
    if (mask & (1u << i)) needs |= terms_[i]->needs();
  geom_.update(x, needs | geometry::kVolume);
  const bool want_grad = !grad.empty();
  if (want_grad) {
    std::fill(adj_.dl.begin(), adj_.dl.end(), 0.0);
    std::fill(adj_.dtheta.begin(), adj_.dtheta.end(), 0.0);
    std::fill(adj_.da.begin(), adj_.da.end(), 0.0);
    std::fill(adj_.ds.begin(), adj_.ds.end(), 0.0);
    std::fill(adj_.dx.begin(), adj_.dx.end(), 0.0);
    adj_.dV = 0;
  }
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (!(mask & (1u << i))) continue;
    Violation v;
    out.per_term[i] = terms_[i]->evaluate(geom_, want_grad ? &adj_ : nullptr, &v);
    out.continued = out.continued || v.continued;
    if (!std::isfinite(out.per_term[i]) && out.feasible) {
      out.feasible = false;
      out.violation = v;
    }
    out.total += out.per_term[i];
  }
  if (want_grad) {
    std::fill(grad.begin(), grad.end(), 0.0);
    if (out.feasible) geom_.backprop(adj_, grad);
  }
  return out;
}

}  // namespace rbc::energy

namespace rbc::energy {

Model::RankOnes Model::gauss_newton(std::span<const double> x, BlockSink& local, unsigned mask) {
  if (!geom_.current_at(x, needs_ | geometry::kVolume)) geom_.update(x, needs_ | geometry::kVolume);
  RankOnes gn;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (!(mask & (1u << i))) continue;
    const auto& t = terms_[i];
    t->gauss_newton(geom_, local);
    if (const GlobalTerm* global = t->global()) {
      std::vector<double> u(dimension());
      gn.w.push_back(global->rank_one(geom_, u));
      gn.u.push_back(std::move(u));
    }
  }
  return gn;
}

void Model::curvature(std::span<const double> x, BlockSink& local, unsigned mask) {
  geom_.update(x, needs_ | geometry::kVolume);
  for (std::size_t i = 0; i < terms_.size(); ++i)
    if (mask & (1u << i)) terms_[i]->curvature(geom_, local);
}

double Model::step_bound(std::span<const double> x) {
  // Without a term that bounds steps, not even the check that the geometry is at x (a pass over
  // both copies of x, at every iteration of a solve).
  if (std::none_of(terms_.begin(), terms_.end(), [](const auto& t) { return t->bounds_steps(); })) return INFINITY;
  if (!geom_.current_at(x, needs_)) geom_.update(x, needs_);  // usually current: x was just evaluated
  double bound = INFINITY;
  for (const auto& t : terms_) bound = std::min(bound, t->step_bound(geom_));
  return bound;
}

}  // namespace rbc::energy
