#include "mesh/mesh_quality.h"

#include <algorithm>
#include <cmath>

namespace rbc::mesh {

double corner_angle(std::span<const double> x, int p, int a, int b) {
  double u[3], v[3];
  for (int i = 0; i < 3; ++i) u[i] = x[3 * a + i] - x[3 * p + i], v[i] = x[3 * b + i] - x[3 * p + i];
  const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return std::atan2(std::hypot(c[0], c[1], c[2]), u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
}

MeshQuality mesh_quality(const TriMesh& mesh, std::span<const double> x) {
  MeshQuality q{180, 0, -1};
  for (int t = 0; t < mesh.num_faces(); ++t) {
    const Face& f = mesh.faces()[t];
    for (int k = 0; k < 3; ++k) {
      const double angle = corner_angle(x, f[k], f[(k + 1) % 3], f[(k + 2) % 3]) * 180 / M_PI;
      if (angle < q.min_angle) q.min_angle = angle, q.worst_face = t;
      q.max_angle = std::max(q.max_angle, angle);
    }
  }
  return q;
}

}  // namespace rbc::mesh
