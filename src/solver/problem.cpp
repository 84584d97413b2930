#include "solver/problem.h"

#include <algorithm>
#include <cmath>

#include "solver/solver.h"

namespace rbc::solver {

Problem::Problem(energy::Model& model, std::vector<double> x0)
    : model_(&model), x_(std::move(x0)), geom_(model.mesh()) {}

energy::Model& Problem::swap_model(energy::Model& m) {
  energy::Model& old = *model_;
  model_ = &m;
  have_last_ = false;  // the cached evaluation was of the other model
  return old;
}

void Problem::set_x(std::vector<double> x) {
  x_ = std::move(x);
}

const energy::Evaluation& Problem::evaluate(std::span<const double> x, std::vector<double>& grad, unsigned mask) {
  grad.resize(x.size());
  const bool repeat =
      have_last_ && mask == last_mask_ && x.size() == last_x_.size() && std::equal(x.begin(), x.end(), last_x_.begin());
  if (repeat) {
    std::copy(last_grad_.begin(), last_grad_.end(), grad.begin());
    return last_;
  }
  ++evaluations_;
  last_ = model_->evaluate_masked(x, grad, mask);
  project(grad);
  last_x_.assign(x.begin(), x.end());
  last_grad_ = grad;
  last_mask_ = mask;
  have_last_ = true;
  return last_;
}

void Problem::set_normal_frame(std::vector<double> normals) {
  normals_ = std::move(normals);
  held_.clear();
  have_last_ = false;  // the cached gradient was projected differently
}

namespace {

double dot(std::span<const double> a, std::span<const double> b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// v_v ← n_v (n_v·v_v).
void onto_normals(std::span<const double> normals, std::span<double> v) {
  for (std::size_t i = 0; i < v.size(); i += 3) {
    const double* n = &normals[i];
    const double c = n[0] * v[i] + n[1] * v[i + 1] + n[2] * v[i + 2];
    for (int k = 0; k < 3; ++k) v[i + k] = c * n[k];
  }
}

}  // namespace

void Problem::hold_rigid_modes(std::span<const double> x) {
  held_.clear();
  if (normals_.empty()) return;
  const std::size_t n = x.size();
  double c[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) c[i % 3] += x[i] / static_cast<double>(n / 3);
  for (int mode = 0; mode < 6; ++mode) {
    std::vector<double> m(n);
    for (std::size_t i = 0; i < n; i += 3) {
      const double r[3] = {x[i] - c[0], x[i + 1] - c[1], x[i + 2] - c[2]};
      if (mode < 3) {
        m[i + mode] = 1;
      } else {  // e_k × r
        const int k = mode - 3, a = (k + 1) % 3, b = (k + 2) % 3;
        m[i + a] = -r[b], m[i + b] = r[a];
      }
    }
    const double rigid = std::sqrt(dot(m, m));
    onto_normals(normals_, m);
    for (int pass = 0; pass < 2; ++pass)  // Gram–Schmidt, twice for orthogonality to rounding
      for (const auto& q : held_) {
        const double a = dot(q, m);
        for (std::size_t i = 0; i < n; ++i) m[i] -= a * q[i];
      }
    const double norm = std::sqrt(dot(m, m));
    if (norm < 0.1 * rigid) continue;
    for (double& e : m) e /= norm;
    held_.push_back(std::move(m));
  }
  have_last_ = false;
}

void Problem::project(std::span<double> v) const {
  if (normals_.empty()) return;
  onto_normals(normals_, v);
  for (const auto& q : held_) {
    const double a = dot(q, v);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] -= a * q[i];
  }
}

double Problem::held_part(std::span<const double> v) const {
  if (held_.empty()) return 0;
  std::vector<double> along(v.size(), 0.0), normal(v.begin(), v.end());
  onto_normals(normals_, normal);
  for (const auto& q : held_) {
    const double a = dot(q, normal);
    for (std::size_t i = 0; i < v.size(); ++i) along[i] += a * q[i];
  }
  double m = 0;
  for (double e : along) m = std::max(m, std::abs(e));
  return m;
}

const geometry::Geometry& Problem::geometry_at(std::span<const double> x, unsigned needs) {
  if (model_->geometry().current_at(x, needs)) return model_->geometry();
  if (!geom_.current_at(x, needs)) geom_.update(x, needs);
  return geom_;
}

Problem::WorstLimit Problem::worst_limit(std::span<const double> x) {
  const geometry::Geometry& g = geometry_at(x, model_->needs() | geometry::kVolume);
  WorstLimit w;
  for (const auto& t : model_->terms()) {
    const energy::LimitUsage u = t->limit_usage(g);
    if (u.fraction > w.fraction) w = {u.fraction, t->name()};
  }
  return w;
}

double Problem::mean_length(std::span<const double> x) {
  return geometry_at(x, geometry::kLengths).mean_length();
}

const energy::GlobalMeasure& Problem::global_measure(energy::Property p) {
  for (const auto& m : measures_)
    if (m->property() == p) return *m;
  const energy::PropertyInfo& i = energy::info(p);
  if (!i.make_measure) throw std::invalid_argument(std::string(i.key) + " is not a global property");
  measures_.push_back(i.make_measure(model_->params()));
  return *measures_.back();
}

double Problem::measure_value(const energy::GlobalMeasure& q, std::span<const double> x) {
  return q.value(geometry_at(x, q.needs()));
}

void Problem::measure_gradient(const energy::GlobalMeasure& q, std::span<const double> x, std::span<double> out) {
  q.gradient(geometry_at(x, q.needs()), out);
}

energy::Model::RankOnes Problem::gauss_newton(std::span<const double> x, energy::BlockSink& local, unsigned mask) {
  return model_->gauss_newton(x, local, mask);
}

void Problem::curvature(std::span<const double> x, energy::BlockSink& local, unsigned mask) {
  model_->curvature(x, local, mask);
}

double Problem::linear_energy(const energy::Evaluation& e) const {
  double sum = 0;
  for (std::size_t i = 0; i < model_->terms().size(); ++i)
    if (model_->terms()[i]->law() == energy::LawKind::Linear) sum += e.per_term[i];
  return sum;
}

double Problem::membrane_energy(const energy::Evaluation& e) const {
  double sum = 0;
  for (std::size_t i = 0; i < model_->terms().size(); ++i)
    if (model_->terms()[i]->law() != energy::LawKind::Linear) sum += std::abs(e.per_term[i]);
  return sum;
}

double Problem::longest_step(std::span<const double> x, const std::vector<double>& d) {
  const double bound = model_->step_bound(x);
  return std::isfinite(bound) ? bound / std::max(largest_displacement(d), 1e-300) : INFINITY;
}

}  // namespace rbc::solver
