#pragma once
// The meshes a scene asks for: the reference (stress-free) surface and the start coordinates.
#include <vector>

#include "config/scene.h"
#include "mesh/shapes.h"

namespace rbc::config {

struct SceneMeshes {
  mesh::Surface reference;    // defines per-element references (docs/model.md §2)
  std::vector<double> start;  // initial coordinates, same connectivity
};

/// Builds (or reads) the reference mesh and the start; `mesh_override` replaces mesh.file/source.
/// Validates both (closed, oriented, manifold, non-degenerate, outward, not self-intersecting).
/// Throws InputError.
SceneMeshes build_meshes(const Scene& s, const std::string& mesh_override = "");

}  // namespace rbc::config
