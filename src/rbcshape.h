#pragma once
// The library's front door for other C++ projects (find_package(rbcshape), target
// rbcshape::rbcshape): a scene from a config file, its model, a solve, a run folder.
//   rbc::config::Scene s = rbc::config::load_scene("discocyte.toml", {"mesh.level=4"});
//   rbc::app::PreparedScene p = rbc::app::prepare_scene(s);
//   rbc::solver::Result r = rbc::solver::solve(*p.model, p.meshes->start, p.scene.solver, {});
#include "app/prepared_scene.h"
#include "config/scene.h"
#include "config/scene_mesh.h"
#include "energy/model.h"
#include "io/run_folder.h"
#include "solver/solver.h"
#include "util/error.h"
#include "util/version.h"

/// The version of the library actually loaded ("0.1.0 (git describe)"), to compare with the
/// headers' rbc::kVersion when a consumer suspects a mismatch.
extern "C" const char* rbcshape_version();
