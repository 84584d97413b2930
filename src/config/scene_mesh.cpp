#include "config/scene_mesh.h"

#include <cmath>

#include "geometry/totals.h"
#include "mesh/cgal_tools.h"
#include "mesh/mesh_io.h"
#include "util/error.h"

namespace rbc::config {
namespace {

mesh::Surface reference_surface(const Scene& s, const std::string& mesh_override) {
  if (!mesh_override.empty()) return mesh::read_mesh(mesh_override);
  const MeshSpec& m = s.mesh;
  if (m.source == MeshSource::File) return mesh::read_mesh(m.file);
  return mesh::generate(m.source == MeshSource::Sphere      ? mesh::Shape::Sphere
                        : m.source == MeshSource::Ellipsoid ? mesh::Shape::Ellipsoid
                                                            : mesh::Shape::Sfs,
                        m.shape);
}

// Radial projection about the centroid onto the sphere of the same mesh area.
std::vector<double> sphere_start(const mesh::Surface& ref) {
  std::vector<double> x = ref.x;
  const int nv = ref.mesh.num_vertices();
  double c[3] = {0, 0, 0};
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) c[k] += x[3 * i + k] / nv;
  for (int i = 0; i < nv; ++i) {
    double* p = &x[3 * i];
    const double r = std::sqrt(std::pow(p[0] - c[0], 2) + std::pow(p[1] - c[1], 2) + std::pow(p[2] - c[2], 2));
    for (int k = 0; k < 3; ++k) p[k] = c[k] + (p[k] - c[k]) / r;
  }
  mesh::rescale_to_area(ref.mesh, x, geometry::total_area(ref.mesh, ref.x));
  return x;
}

// The sphere start with the cap above the plane z = c_z + h R folded inside, by reflection through
// that plane: for 0 < h < 1 the folded cap lies within the sphere, so the cup does not pass through
// itself; its reduced volume falls from 1 towards 0 as h does. The start of a stomatocyte, which
// a minimiser does not find from the oblate reference.
std::vector<double> cup_start(const mesh::Surface& ref, double h) {
  std::vector<double> x = sphere_start(ref);
  const int nv = ref.mesh.num_vertices();
  double cz = 0;
  for (int i = 0; i < nv; ++i) cz += x[3 * i + 2] / nv;
  const double area = geometry::total_area(ref.mesh, x), fold = cz + h * std::sqrt(area / (4 * M_PI));
  for (int i = 0; i < nv; ++i)
    if (x[3 * i + 2] > fold) x[3 * i + 2] = 2 * fold - x[3 * i + 2];
  mesh::rescale_to_area(ref.mesh, x, area);
  return x;
}

// A membrane that passes through itself has no meaningful volume or area difference (a start may
// be allowed to, see start.allow_self_intersection: the model has no self-avoidance).
void check_embedded(const mesh::TriMesh& m, const std::vector<double>& x, const std::string& what) {
  if (const int n = mesh::count_self_intersections(m, x))
    throw InputError(what + ": " + std::to_string(n) + " pairs of faces intersect (the surface passes through itself)");
}

}  // namespace

SceneMeshes build_meshes(const Scene& s, const std::string& mesh_override) {
  mesh::Surface ref = reference_surface(s, mesh_override);
  if (s.mesh.remesh_vertices > 0) {
    const double A = geometry::total_area(ref.mesh, ref.x);
    ref = mesh::remesh_isotropic(ref, mesh::edge_length_for_vertices(A, s.mesh.remesh_vertices));
  }
  mesh::check_geometry(ref.mesh, ref.x, "reference mesh");
  check_embedded(ref.mesh, ref.x, "reference mesh");
  std::vector<double> start;
  if (s.start.shape == StartShape::Sphere) {
    start = sphere_start(ref);
  } else if (s.start.shape == StartShape::Cup) {
    start = cup_start(ref, s.start.cup_height);
  } else if (s.start.shape == StartShape::File) {
    mesh::Surface f = mesh::read_mesh(s.start.file);
    if (f.mesh.faces() != ref.mesh.faces())
      throw InputError(located(s.start.file, 0, "start mesh must have the reference mesh's vertices and faces"));
    start = std::move(f.x);
  } else {
    start = ref.x;
  }
  if (s.start.perturb > 0) mesh::perturb(start, s.start.perturb, static_cast<std::uint64_t>(s.start.seed));
  mesh::check_geometry(ref.mesh, start, "start mesh");
  // A start that is the reference itself (the default) was checked above: at 40 962 vertices a
  // second search took 0.12 s.
  if (!s.start.allow_self_intersection && start != ref.x) check_embedded(ref.mesh, start, "start mesh");
  return {std::move(ref), std::move(start)};
}

}  // namespace rbc::config
