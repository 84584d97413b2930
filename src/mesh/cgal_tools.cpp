#include "mesh/cgal_tools.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <iterator>
#include <stdexcept>

namespace rbc::mesh {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

CgalMesh to_cgal(const TriMesh& mesh, const std::vector<double>& x) {
  CgalMesh m;
  std::vector<CgalMesh::Vertex_index> v;
  v.reserve(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i) v.push_back(m.add_vertex({x[3 * i], x[3 * i + 1], x[3 * i + 2]}));
  for (const Face& f : mesh.faces())
    if (m.add_face(v[f[0]], v[f[1]], v[f[2]]) == CgalMesh::null_face())
      throw std::runtime_error("CGAL refused a face: the mesh is not an oriented 2-manifold");
  return m;
}

}  // namespace

double edge_length_for_vertices(double area, int vertices) {
  return std::sqrt(1.33 * area / vertices);
}

Surface remesh_isotropic(const Surface& in, double h, int iterations) {
  if (!(h > 0)) throw std::invalid_argument("remeshing needs a positive target edge length");
  CgalMesh m = to_cgal(in.mesh, in.x);
  PMP::isotropic_remeshing(faces(m), h, m, CGAL::parameters::number_of_iterations(iterations));
  m.collect_garbage();
  std::vector<double> x;
  x.reserve(3 * m.number_of_vertices());
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    x.insert(x.end(), {p.x(), p.y(), p.z()});
  }
  std::vector<Face> faces;
  faces.reserve(m.number_of_faces());
  for (auto f : m.faces()) {
    Face t;
    int k = 0;
    for (auto v : vertices_around_face(m.halfedge(f), m)) t[k++] = static_cast<int>(v.idx());
    faces.push_back(t);
  }
  TriMesh mesh(static_cast<int>(m.number_of_vertices()), std::move(faces), "remeshed");
  return {std::move(mesh), std::move(x)};
}

int count_self_intersections(const TriMesh& mesh, const std::vector<double>& x) {
  const CgalMesh m = to_cgal(mesh, x);
  std::vector<std::pair<CgalMesh::Face_index, CgalMesh::Face_index>> pairs;
  PMP::self_intersections(faces(m), m, std::back_inserter(pairs));
  return static_cast<int>(pairs.size());
}

}  // namespace rbc::mesh
