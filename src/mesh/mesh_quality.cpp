#include "mesh/mesh_quality.h"

#include <algorithm>
#include <cmath>

namespace rbc::mesh {

MeshQuality mesh_quality(const TriMesh& mesh, std::span<const double> x) {
  MeshQuality q{180, 0, -1};
  for (int t = 0; t < mesh.num_faces(); ++t) {
    const Face& f = mesh.faces()[t];
    for (int k = 0; k < 3; ++k) {
      const double* p = &x[3 * f[k]];
      const double* a = &x[3 * f[(k + 1) % 3]];
      const double* b = &x[3 * f[(k + 2) % 3]];
      double u[3], v[3];
      for (int i = 0; i < 3; ++i) u[i] = a[i] - p[i], v[i] = b[i] - p[i];
      const double cross[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      // atan2(|u × v|, u·v) stays accurate for the near-zero angles this is meant to catch.
      const double angle =
          std::atan2(std::hypot(cross[0], cross[1], cross[2]), u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) * 180 / M_PI;
      if (angle < q.min_angle) q.min_angle = angle, q.worst_face = t;
      q.max_angle = std::max(q.max_angle, angle);
    }
  }
  return q;
}

}  // namespace rbc::mesh
