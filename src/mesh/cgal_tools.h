#pragma once
// The only interface to CGAL (its one translation unit costs ~35 s and ~1.3 GB to compile, and
// brings GPL terms): plain arrays in, plain arrays out.
#include <vector>

#include "mesh/shapes.h"

namespace rbc::mesh {

/// Isotropic remeshing (CGAL Polygon Mesh Processing) to a target edge length h.
/// CGAL projects onto the input polyhedron, so the volume drops slightly; check the result.
Surface remesh_isotropic(const Surface& in, double target_edge_length, int iterations = 5);

/// Edge length that gives about `vertices` vertices on a closed surface of area A (V ≈ 1.33 A / h²).
double edge_length_for_vertices(double area, int vertices);

/// Number of pairs of faces that intersect (0 for an embedded surface).
int count_self_intersections(const TriMesh& mesh, const std::vector<double>& x);

}  // namespace rbc::mesh
