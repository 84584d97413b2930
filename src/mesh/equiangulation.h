#pragma once
// Equiangulation (Surface Evolver's `u`): flips every edge whose two opposite angles sum to more
// than π, the Delaunay criterion, which raises the smallest angle of the pair. The vertices stay
// where they are; only the connectivity changes. For fluid membranes (solver/regularisation.h),
// whose energy does not depend on the triangulation in the continuum limit.
#include <span>
#include <vector>

#include "mesh/tri_mesh.h"

namespace rbc::mesh {

/// Flips edges in `faces` (over `vertices` vertices at x) until none qualifies or `max_passes`
/// passes have run; returns the number of flips. Never creates an edge that exists already or a
/// vertex with fewer than three neighbours, so the mesh stays closed, oriented and manifold.
int equiangulate(int vertices, std::vector<Face>& faces, std::span<const double> x, int max_passes = 50);

}  // namespace rbc::mesh
