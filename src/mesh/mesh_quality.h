#pragma once
// How well shaped a mesh's triangles are: the smallest and largest interior angle over all
// faces. A fluid membrane has no in-plane stiffness, so nothing but the regulariser
// (solver/regularisation.h) keeps its triangles from collapsing; this is what it watches.
#include <span>

#include "mesh/tri_mesh.h"

namespace rbc::mesh {

struct MeshQuality {
  double min_angle = 0, max_angle = 0;  // degrees
  int worst_face = -1;                  // the face with the smallest angle
};

MeshQuality mesh_quality(const TriMesh& mesh, std::span<const double> x);

/// The angle at vertex p of the triangle (p, a, b), radians: atan2(|u × v|, u·v), accurate for the
/// near-zero angles the regulariser watches.
double corner_angle(std::span<const double> x, int p, int a, int b);

}  // namespace rbc::mesh
