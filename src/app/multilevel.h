#pragma once
// Coarse-to-fine (solver.multilevel): the icosphere levels nest (level L + 1 is level L with every
// edge split at its midpoint and projected, its first #V_L vertices those of level L), so the
// scene is solved at level 3 first, each solution prolonged to the next level by midpoint
// subdivision, solved there, and so on; the scene's own level then starts from the prolonged
// shape, with the same reference mesh and model as a direct run. The coarse solves run without
// the stability certificate; the fine one is the run.
#include <span>
#include <string>
#include <vector>

#include "app/prepared_scene.h"
#include "mesh/tri_mesh.h"

namespace rbc::app {

struct CoarseStage {
  int level = 0;
  long evaluations = 0;
  double wall_time = 0;  // s
  bool converged = false;
};

struct CoarseToFine {
  std::vector<CoarseStage> stages;
  long evaluations = 0;       // over the stages
  double wall_time = 0;       // s, over the stages
  std::vector<double> start;  // the prolonged start at the scene's level (empty: the direct start stays)
  std::string note;           // why the direct start stayed, when it did
};

/// The coarser solves for `fine` (its scene's mesh must be generated on the icosphere: sfs, sphere
/// or ellipsoid, not remeshed, not replaced by `mesh_override`, started from the reference or a
/// sphere; InputError otherwise). Progress to stderr unless quiet.
CoarseToFine coarse_to_fine(const PreparedScene& fine, const std::string& mesh_override, bool quiet);

/// x on the coarse mesh (its first `coarse_vertices` vertices are the fine mesh's first) carried
/// to the fine mesh: each other fine vertex at the midpoint of its two coarse neighbours.
/// Throws std::invalid_argument if `fine` is not a midpoint subdivision of those vertices.
std::vector<double> prolong(const mesh::TriMesh& fine, int coarse_vertices, std::span<const double> x);

}  // namespace rbc::app
