#pragma once
// A scene made ready to solve: its meshes built and checked, its start inside every barrier
// limit, its model (continued laws) on the reference mesh. `rbcshape run` and the Python module
// both start here, so they solve the same problem.
#include <memory>
#include <string>

#include "config/scene.h"
#include "config/scene_mesh.h"
#include "energy/model.h"
#include "solver/solver.h"

namespace rbc::app {

struct PreparedScene {
  config::Scene scene;
  std::unique_ptr<config::SceneMeshes> meshes;  // held by pointer: the model refers to the mesh
  std::unique_ptr<energy::Model> model;
};

/// Throws InputError naming the scene file when the start lies outside a barrier limit.
PreparedScene prepare_scene(config::Scene scene, const std::string& mesh_override = "");

/// The pure laws (no continuation past the limits) at x on the scene's reference: `feasible` only
/// inside every barrier limit, with the violation named otherwise. Needs p.meshes, not p.model.
energy::Evaluation pure_evaluation(const PreparedScene& p, const std::vector<double>& x);

/// After a regularised fluid run that flipped edges (solver::Result::faces non-empty): the
/// scene's mesh becomes that connectivity and the model is rebuilt on it, so that everything
/// written afterwards describes the mesh the result lives on.
void adopt_result_mesh(PreparedScene& p, const solver::Result& r);

/// The stability certificate that solve() leaves to its caller after edge flips (solver.stability
/// on, r.faces non-empty): computed with `model` on the flipped mesh, without escapes.
void certify_after_flips(energy::Model& model, const config::Scene& s, solver::Result& r,
                         const solver::Status& status = {});

}  // namespace rbc::app
