#include "geometry/hessians.h"

#include <algorithm>
#include <cmath>

namespace rbc::geometry {
namespace {

using Vec = std::array<double, 3>;
using Mat = std::array<double, 9>;

Vec point(std::span<const double> x, int v) {
  return {x[3 * v], x[3 * v + 1], x[3 * v + 2]};
}
Vec minus(const Vec& a, const Vec& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// [v]× w = v × w.
Mat skew(const Vec& v) {
  return {0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0};
}

// Emits block (i, j) of a triangle's 9×9 Hessian, transposed if need be so that the row vertex
// is the larger.
void emit(const mesh::Face& f, int i, int j, const Mat& h, const HessianBlock& out) {
  if (f[i] >= f[j]) {
    out(f[i], f[j], h.data());
  } else {
    const Mat t = {h[0], h[3], h[6], h[1], h[4], h[7], h[2], h[5], h[8]};
    out(f[j], f[i], t.data());
  }
}

}  // namespace

namespace {

// w ∂²a_t/∂x_i∂x_j of one face. With n = Σ_cyc x_i × x_{i+1}, ∂n/∂x_i = J_i = [x_{i+2} − x_{i+1}]×
// and ∇_i a = J_iᵀ n̂ / 2, so
//   ∂²a/∂x_i∂x_j = (J_iᵀ (I − n̂n̂ᵀ) J_j / |n| + s_ij [n̂]×) / 2,
// s_ij = +1 for j = i + 2, −1 for j = i + 1, 0 for j = i (indices mod 3).
void face_area_hessian(const mesh::Face& f, std::span<const double> x, double w, const HessianBlock& out) {
  const Vec p[3] = {point(x, f[0]), point(x, f[1]), point(x, f[2])};
  const Vec n = cross(minus(p[1], p[0]), minus(p[2], p[0]));
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len == 0) return;
  const Vec u = {n[0] / len, n[1] / len, n[2] / len};
  Mat J[3];
  for (int i = 0; i < 3; ++i) J[i] = skew(minus(p[(i + 2) % 3], p[(i + 1) % 3]));
  Mat P;  // I − n̂n̂ᵀ
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) P[3 * r + c] = (r == c) - u[r] * u[c];
  const Mat S = skew(u);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (f[i] < f[j]) continue;
      const double s = j == (i + 2) % 3 ? 1.0 : j == (i + 1) % 3 ? -1.0 : 0.0;
      Mat h{};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          double v = 0;
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) v += J[i][3 * a + r] * P[3 * a + b] * J[j][3 * b + c];
          h[3 * r + c] = 0.5 * w * (v / len + s * S[3 * r + c]);
        }
      emit(f, i, j, h, out);
    }
}

// w ∂²V_t/∂x_i∂x_j of one face's share V_t = x0·(x1 × x2)/6: −w[x_{i+2}]×/6 for j = i + 1, the
// diagonal blocks vanish.
void face_volume_hessian(const mesh::Face& f, std::span<const double> x, double w, const HessianBlock& out) {
  for (int i = 0; i < 3; ++i) {
    Mat h = skew(point(x, f[(i + 2) % 3]));
    for (double& v : h) v *= -w / 6.0;
    emit(f, i, (i + 1) % 3, h, out);
  }
}

// w ∂²l/∂x²: (I − êêᵀ) w/l on both ends, its negative between them.
void length_hessian(const Geometry& g, int j, double w, const HessianBlock& out) {
  const mesh::Edge& E = g.mesh().edges()[j];
  double grad[6], diag[9], off[9];
  g.length_gradient(j, grad);
  const double *e = grad + 3, k = w / g.length(j);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) diag[3 * r + c] = k * ((r == c) - e[r] * e[c]), off[3 * r + c] = -diag[3 * r + c];
  out(E.v1, E.v1, diag);
  out(E.v2, E.v2, diag);
  out(std::max(E.v1, E.v2), std::min(E.v1, E.v2), off);  // symmetric: (hi, lo) equals its transpose
}

// ∂θ/∂(the four hinge points p[0..11], ordered v1, v2, w3, w4), the faces oriented as in the mesh.
void local_hinge_gradient(const mesh::TriMesh& m, const mesh::Edge& E, const double* p, double out[12]) {
  const int ids[4] = {E.v1, E.v2, E.w3, E.w4};
  auto local = [&](int v) { return &p[3 * (std::find(ids, ids + 4, v) - ids)]; };
  auto face = [&](int t, Vec& n, double& area) {
    const mesh::Face& f = m.faces()[t];
    const double *a = local(f[0]), *b = local(f[1]), *c = local(f[2]);
    n = cross({b[0] - a[0], b[1] - a[1], b[2] - a[2]}, {c[0] - a[0], c[1] - a[1], c[2] - a[2]});
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& v : n) v /= len;
    area = 0.5 * len;
  };
  Vec na, nb;
  double aa, ab;
  face(E.fa, na, aa);
  face(E.fb, nb, ab);
  double e[3], r3[3], r4[3];
  for (int k = 0; k < 3; ++k) e[k] = p[3 + k] - p[k], r3[k] = p[6 + k] - p[k], r4[k] = p[9 + k] - p[k];
  const double l = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  for (double& v : e) v /= l;
  hinge_gradient(e, 1 / l, r3, r4, na.data(), l / (2 * aa), nb.data(), l / (2 * ab), out);
}

// w ∂²θ/∂x² of one hinge by central differences of its exact gradient, with a step of 1e-5 of the
// edge length: truncation (h/l)² ~ 1e-10 and rounding ~ 1e-11 relative, far below what a Newton
// step or an eigenvalue needs (tests/test_hessians.cpp).
void angle_hessian(const Geometry& g, int j, double w, const HessianBlock& out) {
  const mesh::Edge& E = g.mesh().edges()[j];
  const int ids[4] = {E.v1, E.v2, E.w3, E.w4};
  double p[12], plus[12], minus_[12], H[144];
  for (int a = 0; a < 4; ++a)
    for (int k = 0; k < 3; ++k) p[3 * a + k] = g.x()[3 * ids[a] + k];
  const double h = 1e-5 * g.length(j);
  for (int c = 0; c < 12; ++c) {
    const double keep = p[c];
    p[c] = keep + h;
    local_hinge_gradient(g.mesh(), E, p, plus);
    p[c] = keep - h;
    local_hinge_gradient(g.mesh(), E, p, minus_);
    p[c] = keep;
    for (int r = 0; r < 12; ++r) H[12 * r + c] = (plus[r] - minus_[r]) / (2 * h);
  }
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      if (ids[a] < ids[b]) continue;
      Mat block;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          const int i = 3 * a + r, k = 3 * b + c;
          block[3 * r + c] = 0.5 * w * (H[12 * i + k] + H[12 * k + i]);
        }
      out(ids[a], ids[b], block.data());
    }
}

}  // namespace

void total_area_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out) {
  for (const mesh::Face& f : mesh.faces()) face_area_hessian(f, x, 1.0, out);
}

void volume_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out) {
  for (const mesh::Face& f : mesh.faces()) face_volume_hessian(f, x, 1.0, out);
}

void adjoint_hessian(const Geometry& g, const Adjoint& adj, const HessianBlock& out) {
  const mesh::TriMesh& m = g.mesh();
  for (int j = 0; j < m.num_edges(); ++j) {
    if (adj.dl[j] != 0) length_hessian(g, j, adj.dl[j], out);
    if (adj.dtheta[j] != 0) angle_hessian(g, j, adj.dtheta[j], out);
  }
  std::vector<double> da = adj.da;
  for (int j = 0; j < m.num_edges() && !adj.ds.empty(); ++j)
    da[m.edges()[j].fa] += adj.ds[j], da[m.edges()[j].fb] += adj.ds[j];
  for (int t = 0; t < m.num_faces(); ++t) {
    if (da[t] != 0) face_area_hessian(m.faces()[t], g.x(), da[t], out);
    if (adj.dV != 0) face_volume_hessian(m.faces()[t], g.x(), adj.dV, out);
  }
}

}  // namespace rbc::geometry
