#include "app/multilevel.h"

#include <array>
#include <cstdio>
#include <stdexcept>

#include "util/error.h"

namespace rbc::app {
namespace {

// The coarsest level solved: 642 vertices, where the discocyte is already resolved (its
// observables within a few per cent of level 4's) and a solve costs ~0.1 s.
constexpr int kCoarsest = 3;

}  // namespace

std::vector<double> prolong(const mesh::TriMesh& fine, int coarse_vertices, std::span<const double> x) {
  const int nv = fine.num_vertices();
  if (coarse_vertices > nv || static_cast<int>(x.size()) != 3 * coarse_vertices)
    throw std::invalid_argument("prolong: sizes do not match");
  // A vertex born at a coarse edge's midpoint is joined to both ends of that edge and to no other
  // coarse vertex.
  std::vector<std::array<int, 2>> parents(nv, {-1, -1});
  auto note = [&](int child, int parent) {
    if (child < coarse_vertices || parent >= coarse_vertices) return;
    std::array<int, 2>& p = parents[child];
    if (p[0] < 0)
      p[0] = parent;
    else if (p[1] < 0)
      p[1] = parent;
    else
      throw std::invalid_argument("prolong: vertex " + std::to_string(child) + " has more than two coarse neighbours");
  };
  for (const mesh::Edge& e : fine.edges()) note(e.v1, e.v2), note(e.v2, e.v1);
  std::vector<double> out(3 * static_cast<std::size_t>(nv));
  std::copy(x.begin(), x.end(), out.begin());
  for (int v = coarse_vertices; v < nv; ++v) {
    const auto [a, b] = parents[v];
    if (b < 0) throw std::invalid_argument("prolong: vertex " + std::to_string(v) + " is not an edge midpoint");
    for (int k = 0; k < 3; ++k) out[3 * v + k] = 0.5 * (x[3 * a + k] + x[3 * b + k]);
  }
  return out;
}

CoarseToFine coarse_to_fine(const PreparedScene& fine, const std::string& mesh_override, bool quiet) {
  const config::Scene& s = fine.scene;
  if (!mesh_override.empty() || s.mesh.source == config::MeshSource::File || s.mesh.remesh_vertices > 0 ||
      (s.start.shape != config::StartShape::Reference && s.start.shape != config::StartShape::Sphere))
    throw InputError(s.source +
                     ": solver.multilevel needs a mesh generated on the icosphere (mesh.source sfs, sphere or "
                     "ellipsoid, no mesh.remesh_vertices, no --mesh) and start.shape reference or sphere");
  CoarseToFine out;
  std::vector<double> x;  // the last coarse solution
  int coarse_vertices = 0;
  for (int level = kCoarsest; level < s.mesh.shape.level; ++level) {
    config::Scene c = s;
    c.mesh.shape.level = level;
    c.solver.multilevel = false;
    c.solver.stability = solver::StabilityMode::Off;
    c.solver.escape_saddles = false;
    PreparedScene p = prepare_scene(c);
    if (!x.empty()) {
      std::vector<double> start = prolong(p.meshes->reference.mesh, coarse_vertices, x);
      if (!pure_evaluation(p, start).feasible) {
        out.note = "the prolonged level-" + std::to_string(level - 1) + " shape is outside a limit at level " +
                   std::to_string(level) + "; that level started from the scene's start";
      } else {
        p.meshes->start = std::move(start);
      }
    }
    const solver::Result r = solver::solve(*p.model, p.meshes->start, c.solver);
    out.stages.push_back({level, r.evaluations, r.wall_time, r.converged});
    out.evaluations += r.evaluations;
    out.wall_time += r.wall_time;
    if (!quiet)
      std::fprintf(stderr, "multilevel: level %d (%d vertices) %s in %ld evaluations, %.2f s\n", level,
                   p.model->mesh().num_vertices(), r.converged ? "converged" : "NOT converged", r.evaluations,
                   r.wall_time);
    if (!r.converged || !r.faces.empty()) {
      out.note = "level " + std::to_string(level) +
                 (r.converged ? " flipped edges (the levels no longer nest)" : " did not converge") +
                 "; the scene's level starts from its own start";
      return out;
    }
    x = r.x;
    coarse_vertices = p.model->mesh().num_vertices();
  }
  if (x.empty()) return out;  // the scene is at the coarsest level already
  std::vector<double> start = prolong(fine.meshes->reference.mesh, coarse_vertices, x);
  if (!pure_evaluation(fine, start).feasible) {
    out.note = "the prolonged shape is outside a limit at the scene's level; it starts from its own start";
    return out;
  }
  out.start = std::move(start);
  return out;
}

}  // namespace rbc::app
