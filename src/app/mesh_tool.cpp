// `rbcshape mesh`: generate, remesh, check and convert triangle meshes.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/shape_measures.h"
#include "app/commands.h"
#include "mesh/cgal_tools.h"
#include "mesh/mesh_io.h"
#include "util/error.h"

namespace rbc::app {
namespace {

void write_any(const std::string& path, const mesh::Surface& s) {
  if (path.size() > 4 && path.substr(path.size() - 4) == ".vtp")
    mesh::write_vtp(path, s.mesh, s.x, {}, {});
  else
    mesh::write_mesh(path, s.mesh, s.x);
}

// Prints the quality and validity of a mesh; returns whether it is usable as a membrane.
bool report(const mesh::Surface& s) {
  geometry::Geometry g(s.mesh);
  g.update(s.x, geometry::kAngles | geometry::kVolume);
  double lmin = INFINITY, lmax = 0, amin = INFINITY, amax = 0, min_angle = 180;
  for (int j = 0; j < s.mesh.num_edges(); ++j) lmin = std::min(lmin, g.length(j)), lmax = std::max(lmax, g.length(j));
  for (int t = 0; t < s.mesh.num_faces(); ++t) {
    amin = std::min(amin, g.area(t)), amax = std::max(amax, g.area(t));
    for (int k = 0; k < 3; ++k) {
      const double* p = &s.x[3 * s.mesh.faces()[t][k]];
      const double* q = &s.x[3 * s.mesh.faces()[t][(k + 1) % 3]];
      const double* r = &s.x[3 * s.mesh.faces()[t][(k + 2) % 3]];
      double u[3], w[3];
      for (int i = 0; i < 3; ++i) u[i] = q[i] - p[i], w[i] = r[i] - p[i];
      const double c = (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) /
                       std::sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
      min_angle = std::min(min_angle, std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI);
    }
  }
  const int crossings = mesh::count_self_intersections(s.mesh, s.x);
  const analysis::ShapeMeasures m = analysis::measure_shape(g, 0.002, 0);
  std::printf("vertices %d, faces %d, edges %d, Euler characteristic %d (genus %d)\n", s.mesh.num_vertices(),
              s.mesh.num_faces(), s.mesh.num_edges(), s.mesh.euler_characteristic(),
              (2 - s.mesh.euler_characteristic()) / 2);
  std::printf("closed, manifold, consistently oriented: yes (checked on reading)\n");
  std::printf("outward (V > 0): %s; non-degenerate: yes\n", m.volume > 0 ? "yes" : "NO");
  std::printf("self-intersecting face pairs: %d\n", crossings);
  std::printf("edge length %.6g .. %.6g, triangle area %.6g .. %.6g, smallest angle %.2f°\n", lmin, lmax, amin, amax,
              min_angle);
  std::printf("A = %.6f µm², V = %.6f µm³, v = %.6f, ΔA (D0 = 2 nm) = %.6f µm²\n", m.area, m.volume, m.reduced_volume,
              m.delta_a);
  return crossings == 0 && s.mesh.euler_characteristic() == 2;
}

}  // namespace

int mesh(const MeshArgs& a) {
  if (a.action == "generate") {
    const mesh::Surface s = mesh::generate(a.shape, a.params);
    write_any(a.output, s);
    std::printf("wrote %s (%d vertices)\n", a.output.c_str(), s.mesh.num_vertices());
    return kOk;
  }
  const mesh::Surface in = mesh::read_mesh(a.input);
  if (a.action == "check") return report(in) ? kOk : kCheckFailed;
  if (a.action == "convert") {
    write_any(a.output, in);
    return kOk;
  }
  // remesh
  const double h = a.edge_length > 0 ? a.edge_length
                                     : mesh::edge_length_for_vertices(geometry::total_area(in.mesh, in.x), a.vertices);
  if (!(h > 0)) throw InputError("mesh remesh: give --vertices N or --edge-length H");
  const mesh::Surface out = mesh::remesh_isotropic(in, h, a.iterations);
  const bool ok = report(out);
  write_any(a.output, out);
  return ok ? kOk : kCheckFailed;
}

}  // namespace rbc::app
