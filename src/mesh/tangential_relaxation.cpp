#include "mesh/tangential_relaxation.h"

#include <cmath>

namespace rbc::mesh {
namespace {

// Adds each face's area-weighted normal (2a n) to its vertices' entries of `normal` and, if
// `centroid` is non-null, its area-weighted centroid (a c) and area to `centroid` and `weight`.
void accumulate(const TriMesh& mesh, const std::vector<double>& x, std::vector<double>& normal,
                std::vector<double>* centroid, std::vector<double>* weight) {
  for (const Face& f : mesh.faces()) {
    const double *p = &x[3 * f[0]], *q = &x[3 * f[1]], *r = &x[3 * f[2]];
    double u[3], v[3];
    for (int i = 0; i < 3; ++i) u[i] = q[i] - p[i], v[i] = r[i] - p[i];
    const double n2[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double area = 0.5 * std::hypot(n2[0], n2[1], n2[2]);
    for (int w : f) {
      for (int i = 0; i < 3; ++i) normal[3 * w + i] += n2[i];
      if (!centroid) continue;
      (*weight)[w] += area;
      for (int i = 0; i < 3; ++i) (*centroid)[3 * w + i] += area * (p[i] + q[i] + r[i]) / 3;
    }
  }
}

void normalise(std::vector<double>& n) {
  for (std::size_t i = 0; i < n.size(); i += 3) {
    const double len = std::hypot(n[i], n[i + 1], n[i + 2]);
    if (len > 0)
      for (int k = 0; k < 3; ++k) n[i + k] /= len;
  }
}

}  // namespace

std::vector<double> vertex_normals(const TriMesh& mesh, const std::vector<double>& x) {
  std::vector<double> normal(x.size(), 0.0);
  accumulate(mesh, x, normal, nullptr, nullptr);
  normalise(normal);
  return normal;
}

void relax_tangentially(const TriMesh& mesh, std::vector<double>& x, int sweeps) {
  const int nv = mesh.num_vertices();
  std::vector<double> centroid(3 * nv), normal(3 * nv), weight(nv);
  for (int s = 0; s < sweeps; ++s) {
    std::fill(centroid.begin(), centroid.end(), 0.0);
    std::fill(normal.begin(), normal.end(), 0.0);
    std::fill(weight.begin(), weight.end(), 0.0);
    accumulate(mesh, x, normal, &centroid, &weight);
    normalise(normal);
    for (int w = 0; w < nv; ++w) {
      if (!(weight[w] > 0)) continue;
      const double* n = &normal[3 * w];
      double d[3], dn = 0;
      for (int i = 0; i < 3; ++i) d[i] = centroid[3 * w + i] / weight[w] - x[3 * w + i], dn += d[i] * n[i];
      for (int i = 0; i < 3; ++i) x[3 * w + i] += d[i] - dn * n[i];
    }
  }
}

}  // namespace rbc::mesh
