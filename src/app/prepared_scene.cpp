#include "app/prepared_scene.h"

#include "solver/stability.h"
#include "solver/target_staging.h"
#include "util/error.h"

namespace rbc::app {

energy::Evaluation pure_evaluation(const PreparedScene& p, const std::vector<double>& x) {
  const mesh::Surface& ref = p.meshes->reference;
  energy::Model pure(ref.mesh, ref.x, p.scene.model, false);
  return pure.evaluate(x);
}

namespace {

// A start outside a barrier limit is refused: the pure laws must be finite there. The limits are
// those of the run's first target stage when it stages its targets (solver/target_staging.h).
void check_start(const PreparedScene& p) {
  const mesh::Surface& ref = p.meshes->reference;
  energy::Evaluation e = pure_evaluation(p, p.meshes->start);
  std::string staged;
  if (!e.feasible) {
    solver::Problem problem(*p.model, p.meshes->start);
    if (const auto first = solver::first_stage(problem, p.scene.solver)) {
      e = energy::Model(ref.mesh, ref.x, *first, false).evaluate(p.meshes->start);
      staged = ", at the targets and at its first target stage's";
    }
  }
  if (!e.feasible)
    throw InputError(p.scene.source + ": the start mesh is outside the limits of term '" + e.violation.term + "'" +
                     (e.violation.element >= 0 ? " at element " + std::to_string(e.violation.element) : "") + staged +
                     ": δ = " + std::to_string(e.violation.delta) + " not in (" + std::to_string(e.violation.lower) +
                     ", " + std::to_string(e.violation.upper) + "); change the start (start.*) or the limits");
}

}  // namespace

PreparedScene prepare_scene(config::Scene scene, const std::string& mesh_override) {
  PreparedScene p;
  p.scene = std::move(scene);
  p.meshes = std::make_unique<config::SceneMeshes>(config::build_meshes(p.scene, mesh_override));
  const auto& ref = p.meshes->reference;
  p.model = std::make_unique<energy::Model>(ref.mesh, ref.x, p.scene.model, /*continued=*/true);
  check_start(p);
  return p;
}

void adopt_result_mesh(PreparedScene& p, const solver::Result& r) {
  if (r.faces.empty()) return;
  p.model.reset();  // it refers to the mesh replaced below
  mesh::Surface& ref = p.meshes->reference;
  ref.mesh = mesh::TriMesh(ref.mesh.num_vertices(), r.faces, "the regularised mesh");
  ref.x = r.x;
  p.model = std::make_unique<energy::Model>(ref.mesh, ref.x, p.scene.model, /*continued=*/true);
}

void certify_after_flips(energy::Model& model, const config::Scene& s, solver::Result& r,
                         const solver::Status& status) {
  if (r.faces.empty() || s.solver.stability != solver::StabilityMode::On || r.stop_reason == "interrupted") return;
  solver::StabilityOptions so;
  so.modes = s.solver.stability_modes;
  so.progress = status;
  r.stability = solver::certify(model, r, s.solver, so);
}

}  // namespace rbc::app
