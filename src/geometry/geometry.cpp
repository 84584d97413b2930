#include "geometry/geometry.h"

#include <algorithm>
#include <cmath>

#include "geometry/hinge_angle.h"
#include "util/parallel.h"

namespace rbc::geometry {
namespace {

inline void sub(const double* a, const double* b, double* out) {
  out[0] = a[0] - b[0], out[1] = a[1] - b[1], out[2] = a[2] - b[2];
}
inline void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
inline double dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline void axpy(double s, const double* a, double* out) {
  out[0] += s * a[0], out[1] += s * a[1], out[2] += s * a[2];
}

}  // namespace

void Adjoint::reset(const mesh::TriMesh& m, unsigned needs) {
  if (needs & kCoordinates)
    dx.assign(3 * m.num_vertices(), 0.0);
  else
    dx.clear();
  dl.assign(m.num_edges(), 0.0);
  dtheta.assign(m.num_edges(), 0.0);
  ds.assign(m.num_edges(), 0.0);
  da.assign(m.num_faces(), 0.0);
  dV = 0;
}

Geometry::Geometry(const mesh::TriMesh& mesh)
    : mesh_(mesh),
      parallel_(mesh.num_vertices() >= parallel::kThresholdVertices && parallel::max_threads() > 1),
      len_(mesh.num_edges()),
      unit_(3 * mesh.num_edges()),
      normal_(3 * mesh.num_faces()),
      area_(mesh.num_faces()),
      theta_(mesh.num_edges()) {}

bool Geometry::current_at(std::span<const double> x, unsigned needs) const {
  return (computed_ & needs) == needs && x.size() == x_.size() && std::equal(x.begin(), x.end(), x_.begin());
}

void Geometry::update(std::span<const double> x, unsigned needs) {
  x_.assign(x.begin(), x.end());
  if (needs & kAngles) needs |= kAreas | kLengths;
  computed_ = needs & (kAreas | kVolume) ? needs | kAreas | kVolume : needs;  // one face loop gives both
  computed_ |= kCoordinates;                                                  // x_ is always current
  const auto& faces = mesh_.faces();
  const auto& edges = mesh_.edges();
  if (needs & kLengths)
    parallel::for_each(mesh_.num_edges(), parallel_, [&](int j) {
      double* e = &unit_[3 * j];
      sub(&x[3 * edges[j].v2], &x[3 * edges[j].v1], e);
      const double l = std::sqrt(dot(e, e)), inv = 1.0 / l;
      len_[j] = l;
      e[0] *= inv, e[1] *= inv, e[2] *= inv;
    });
  if (needs & (kAreas | kVolume)) {
    const double vol = parallel::sum(mesh_.num_faces(), parallel_, [&](int t) {
      const double *p = &x[3 * faces[t][0]], *q = &x[3 * faces[t][1]], *r = &x[3 * faces[t][2]];
      double u[3], w[3], n[3], qr[3];
      sub(q, p, u);
      sub(r, p, w);
      cross(u, w, n);
      const double nn = std::sqrt(dot(n, n));
      area_[t] = 0.5 * nn;
      const double inv = 1.0 / nn;
      for (int k = 0; k < 3; ++k) normal_[3 * t + k] = n[k] * inv;
      cross(q, r, qr);
      return dot(p, qr);
    });
    volume_ = vol / 6.0;
  }
  if (needs & kAngles)
    parallel::for_each(mesh_.num_edges(), parallel_, [&](int j) {
      const double *na = &normal_[3 * edges[j].fa], *nb = &normal_[3 * edges[j].fb];
      double c[3];
      cross(na, nb, c);
      theta_[j] = hinge_angle(dot(c, &unit_[3 * j]), dot(na, nb));
    });
}

double Geometry::total_area() const {
  double s = 0;
  for (double a : area_) s += a;
  return s;
}

double Geometry::mean_length() const {
  double s = 0;
  for (double l : len_) s += l;
  return s / static_cast<double>(len_.size());
}

double Geometry::delta_a(double D0) const {
  double s = 0;
  for (int j = 0; j < mesh_.num_edges(); ++j) s += len_[j] * theta_[j];
  return D0 * s;
}

double Geometry::delta_a_prime(double D0, double eps) const {
  double s = 0;
  for (int j = 0; j < mesh_.num_edges(); ++j) s += len_[j] * smooth_abs(theta_[j], eps);
  return D0 * s;
}

void Geometry::length_gradient(int j, double out[6]) const {
  const double* e = &unit_[3 * j];
  for (int k = 0; k < 3; ++k) out[k] = -e[k], out[3 + k] = e[k];
}

void Geometry::area_gradient(int t, double out[9]) const {
  const double* n = &normal_[3 * t];
  const auto& f = mesh_.faces()[t];
  for (int k = 0; k < 3; ++k) {
    double qr[3];
    sub(&x_[3 * f[(k + 2) % 3]], &x_[3 * f[(k + 1) % 3]], qr);
    cross(n, qr, &out[3 * k]);  // ½ n × (x_r − x_q)
    for (int i = 0; i < 3; ++i) out[3 * k + i] *= 0.5;
  }
}

void Geometry::angle_gradient(int j, double out[12]) const {
  const mesh::Edge& E = mesh_.edges()[j];
  double r3[3], r4[3];
  sub(&x_[3 * E.w3], &x_[3 * E.v1], r3);
  sub(&x_[3 * E.w4], &x_[3 * E.v1], r4);
  hinge_gradient(&unit_[3 * j], len_[j], r3, r4, &normal_[3 * E.fa], area_[E.fa], &normal_[3 * E.fb], area_[E.fb], out);
}

void hinge_gradient(const double* e, double l, const double* r3, const double* r4, const double* na, double aa,
                    const double* nb, double ab, double out[12]) {
  const double s3 = dot(r3, e) / l, s4 = dot(r4, e) / l;
  // n/h with h = 2a/l the wing height (the standard hinge gradient; sums to zero, no arccos).
  const double ca = l / (2 * aa), cb = l / (2 * ab);
  for (int k = 0; k < 3; ++k) {
    out[k] = (1 - s3) * ca * na[k] + (1 - s4) * cb * nb[k];
    out[3 + k] = s3 * ca * na[k] + s4 * cb * nb[k];
    out[6 + k] = -ca * na[k];
    out[9 + k] = -cb * nb[k];
  }
}

void Geometry::backprop(const Adjoint& adj, std::span<double> g) const {
  const auto& faces = mesh_.faces();
  const auto& edges = mesh_.edges();
  double k[12];
  for (int j = 0; j < mesh_.num_edges(); ++j) {
    const mesh::Edge& E = edges[j];
    if (const double d = adj.dl[j]; d != 0) {
      length_gradient(j, k);
      axpy(d, k, &g[3 * E.v1]);
      axpy(d, k + 3, &g[3 * E.v2]);
    }
    if (const double d = adj.dtheta[j]; d != 0) {
      angle_gradient(j, k);
      axpy(d, k, &g[3 * E.v1]);
      axpy(d, k + 3, &g[3 * E.v2]);
      axpy(d, k + 6, &g[3 * E.w3]);
      axpy(d, k + 9, &g[3 * E.w4]);
    }
  }
  const std::vector<double>* da = &adj.da;
  if (!adj.ds.empty()) {
    da_ = adj.da;
    for (int j = 0; j < mesh_.num_edges(); ++j) da_[edges[j].fa] += adj.ds[j], da_[edges[j].fb] += adj.ds[j];
    da = &da_;
  }
  for (int t = 0; t < mesh_.num_faces(); ++t)
    if (const double d = (*da)[t]; d != 0) {
      area_gradient(t, k);
      for (int v = 0; v < 3; ++v) axpy(d, k + 3 * v, &g[3 * faces[t][v]]);
    }
  if (adj.dV != 0)
    for (int t = 0; t < mesh_.num_faces(); ++t)
      for (int v = 0; v < 3; ++v) {
        const int p = faces[t][v], q = faces[t][(v + 1) % 3], r = faces[t][(v + 2) % 3];
        double c3[3];
        cross(&x_[3 * q], &x_[3 * r], c3);
        axpy(adj.dV / 6.0, c3, &g[3 * p]);  // ∂V/∂x_p = (1/6) x_q × x_r
      }
  for (std::size_t i = 0; i < adj.dx.size(); ++i) g[i] += adj.dx[i];
}

}  // namespace rbc::geometry
