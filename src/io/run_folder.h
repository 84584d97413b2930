#pragma once
// The run folder: config.toml (resolved, with version and units), history.csv, final.ply,
// final.vtp, summary.json, shape.png. Every file is written atomically.
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/shape_class.h"
#include "analysis/shape_measures.h"
#include "config/scene.h"
#include "energy/model.h"
#include "solver/solver.h"

namespace rbc::io {

/// Where a run writes: --out, else output.dir, else out/<name> under the current directory,
/// unless that is inside rbcshape's source tree (then ${TMPDIR:-/tmp}/rbcshape/<name>).
std::string run_folder(const config::Scene& s, const std::string& out_option);
/// The same rule for any named output (a sweep's folder): option, else configured, else out/<name>.
std::string output_folder(const std::string& name, const std::string& configured, const std::string& out_option);

/// A run folder's summary.json, or null if it is missing or damaged (a sweep's case then runs again).
nlohmann::json read_summary(const std::string& run_dir);

/// Summary of a finished (or stopped) run; the keys are the stable contract documented in README.
nlohmann::json summary_json(const config::Scene& s, energy::Model& model, const solver::Result& r);

/// The stability certificate, as summary.json's "stability" object.
nlohmann::json stability_json(const solver::Stability& st);

/// Every measure of a shape, as summary.json's "measures" object (simulation units).
nlohmann::json measures_json(const analysis::ShapeMeasures& m);

/// The shape class and its criteria, as summary.json's "shape" object.
nlohmann::json shape_json(const analysis::ShapeClass& c);

/// Writes every output file of the run into `dir` (created if needed). Returns the summary.
/// earlier_history: rows of a run this one resumed, kept ahead of its own in history.csv.
nlohmann::json write_run(const std::string& dir, const config::Scene& s, energy::Model& model, const solver::Result& r,
                         bool plot, const std::string& earlier_history = "", const nlohmann::json& extra = {});

}  // namespace rbc::io
