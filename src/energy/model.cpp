#include "energy/model.h"

#include <algorithm>

#include "util/error.h"

namespace rbc::energy {

Model::Model(const mesh::TriMesh& mesh, std::span<const double> reference_x, const ModelParams& p, bool continued)
    : mesh_(mesh), params_(p), geom_(mesh) {
  const auto issues = validate(p);
  if (!issues.empty()) throw InputError(issues.front().key + ": " + issues.front().message);
  geometry::Geometry ref(mesh);
  ref.update(reference_x, geometry::kAngles | geometry::kVolume);
  for (Property prop : kAllProperties)
    if (auto t = make_term(prop, p, ref, continued)) {
      needs_ |= t->needs();
      terms_.push_back(std::move(t));
    }
  adj_.reset(mesh);
}

Evaluation Model::evaluate(std::span<const double> x, std::span<double> grad, int only_term) {
  Evaluation out;
  out.per_term.assign(terms_.size(), 0.0);
  const unsigned needs = only_term >= 0 ? terms_.at(only_term)->needs() : needs_;
  geom_.update(x, needs | geometry::kVolume);
  const bool want_grad = !grad.empty();
  if (want_grad) {
    std::fill(adj_.dl.begin(), adj_.dl.end(), 0.0);
    std::fill(adj_.dtheta.begin(), adj_.dtheta.end(), 0.0);
    std::fill(adj_.da.begin(), adj_.da.end(), 0.0);
    adj_.dV = 0;
  }
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (only_term >= 0 && static_cast<int>(i) != only_term) continue;
    Violation v;
    out.per_term[i] = terms_[i]->evaluate(geom_, want_grad ? &adj_ : nullptr, &v);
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

Model::RankOnes Model::gauss_newton(std::span<const double> x, BlockSink& local) {
  geom_.update(x, needs_ | geometry::kVolume);
  RankOnes gn;
  for (const auto& t : terms_) {
    t->gauss_newton(geom_, local);
    std::vector<double> u(dimension());
    if (const double w = t->rank_one(geom_, u); w >= 0) {
      gn.u.push_back(std::move(u));
      gn.w.push_back(w);
    }
  }
  return gn;
}

}  // namespace rbc::energy
