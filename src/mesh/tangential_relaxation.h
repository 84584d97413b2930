#pragma once
// Vertex averaging along the surface, as Surface Evolver's `V` does it: each vertex moves toward
// the area-weighted centroid of its faces' centroids, with the move projected onto its tangent
// plane (the area-weighted normal), so that the shape changes only at second order while the
// triangles even out. For fluid membranes, whose energy does not see where vertices sit on the
// surface (solver/regularisation.h).
#include <vector>

#include "mesh/tri_mesh.h"

namespace rbc::mesh {

/// Unit vertex normals (3·#V): the area-weighted normals of each vertex's faces.
std::vector<double> vertex_normals(const TriMesh& mesh, const std::vector<double>& x);

/// `sweeps` Jacobi sweeps over all vertices (each from the previous sweep's positions).
void relax_tangentially(const TriMesh& mesh, std::vector<double>& x, int sweeps);

}  // namespace rbc::mesh
