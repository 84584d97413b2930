#include "geometry/hessians.h"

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

void total_area_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out) {
  // With n = Σ_cyc x_i × x_{i+1}, ∂n/∂x_i = J_i = [x_{i+2} − x_{i+1}]× and ∇_i A = J_iᵀ n̂ / 2, so
  //   ∂²A/∂x_i∂x_j = (J_iᵀ (I − n̂n̂ᵀ) J_j / |n| + s_ij [n̂]×) / 2,
  // s_ij = +1 for j = i + 2, −1 for j = i + 1, 0 for j = i (indices mod 3).
  for (const mesh::Face& f : mesh.faces()) {
    const Vec p[3] = {point(x, f[0]), point(x, f[1]), point(x, f[2])};
    const Vec n = cross(minus(p[1], p[0]), minus(p[2], p[0]));
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0) continue;
    const Vec u = {n[0] / len, n[1] / len, n[2] / len};
    Mat J[3];
    for (int i = 0; i < 3; ++i) J[i] = skew(minus(p[(i + 2) % 3], p[(i + 1) % 3]));
    Mat P;  // I − n̂n̂ᵀ
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) P[3 * r + c] = (r == c) - u[r] * u[c];
    const Mat S = skew(u);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double s = j == (i + 2) % 3 ? 1.0 : j == (i + 1) % 3 ? -1.0 : 0.0;
        Mat h{};
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            double v = 0;
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) v += J[i][3 * a + r] * P[3 * a + b] * J[j][3 * b + c];
            h[3 * r + c] = 0.5 * (v / len + s * S[3 * r + c]);
          }
        if (f[i] >= f[j]) emit(f, i, j, h, out);
      }
  }
}

void volume_hessian(const mesh::TriMesh& mesh, std::span<const double> x, const HessianBlock& out) {
  // ∂²/∂x_i∂x_{i+1} of x0·(x1 × x2)/6 is −[x_{i+2}]×/6; the diagonal blocks vanish.
  for (const mesh::Face& f : mesh.faces())
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      const Vec p = point(x, f[(i + 2) % 3]);
      Mat h = skew(p);
      for (double& v : h) v /= -6.0;
      emit(f, i, j, h, out);
    }
}

}  // namespace rbc::geometry
