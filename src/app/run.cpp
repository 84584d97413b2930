// `rbcshape run` and `rbcshape compare`: solve a scene, write its run folder.

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "app/multilevel.h"
#include "app/prepared_scene.h"
#include "app/progress_line.h"
#include "app/scene_input.h"
#include "io/checkpoint_file.h"
#include "io/run_folder.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/interrupt.h"

namespace rbc::app {
namespace {

// Exit code of a run: 0 converged, 3 not converged, 4 interrupted.
int run_exit_code(const solver::Result& r) {
  if (r.stop_reason == "interrupted") return kInterrupted;
  return r.converged ? kOk : kNotConverged;
}

// A solver named on the command line (CLI11 has checked it is one of the names).
solver::Method parse_method(const std::string& name) {
  if (const auto m = solver::method_named(name)) return *m;
  throw InputError("--solver " + name + ": unknown solver");
}

// A prepared scene and what solving it gave.
struct Execution {
  PreparedScene p;
  solver::Result result;
  std::string earlier_history;  // --resume: the rows the interrupted run had written
  double prepare_time = 0;      // s: the config read, the meshes built and checked, the model set up
  CoarseToFine multilevel;      // solver.multilevel: the coarser solves before this one
};

// summary.json's account of the coarse-to-fine solves (none: null).
nlohmann::json multilevel_json(const CoarseToFine& m) {
  nlohmann::json stages = nlohmann::json::array();
  for (const CoarseStage& c : m.stages)
    stages.push_back(
        {{"level", c.level}, {"evaluations", c.evaluations}, {"wall_time_s", c.wall_time}, {"converged", c.converged}});
  return {{"stages", stages},
          {"prolonged_start", !m.start.empty()},
          {"note", m.note},
          {"coarse_evaluations", m.evaluations},
          {"coarse_wall_time_s", m.wall_time}};
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The keys a resumed run may change: how long it may go on and how often it saves.
bool resumable_override(const std::string& kv) {
  for (const char* k : {"solver.max_evaluations=", "solver.t_max=", "solver.checkpoint_every="})
    if (kv.rfind(k, 0) == 0) return true;
  return false;
}

// The data rows of a run folder's history.csv (comment and header lines dropped).
std::string history_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line, rows;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    rows += line + "\n";
  }
  return rows;
}

// Solves the scene of `a` (or, with --resume, the run in a.resume) and checkpoints into `dir`.
Execution execute(const RunArgs& a, const std::string& method, const std::string& dir) {
  const auto start = std::chrono::steady_clock::now();
  Execution ex;
  SceneArgs scene_args = a.scene;
  if (!a.resume.empty()) {
    if (!a.scene.scene.empty() || !method.empty() || !a.scene.mesh.empty())
      throw InputError("--resume " + a.resume +
                       ": the run folder's config.toml is the scene; give no SCENE, --solver or --mesh");
    for (const std::string& kv : a.scene.overrides)
      if (!resumable_override(kv))
        throw InputError(
            "--resume: --set " + kv +
            " would change the run; only solver.max_evaluations, solver.t_max and solver.checkpoint_every may");
    scene_args.scene = a.resume + "/config.toml";
  }
  config::Scene scene = load(scene_args);
  if (!method.empty()) scene.solver.method = parse_method(method);
  // A single run certifies its end state unless told not to (a sweep's cases are told, sweep.cpp).
  if (scene.solver.stability == solver::StabilityMode::Auto) scene.solver.stability = solver::StabilityMode::On;
  ex.p = prepare_scene(std::move(scene), a.scene.mesh);
  const solver::Options& o = ex.p.scene.solver;
  install_interrupt_handlers();
  if (o.multilevel && a.resume.empty()) {
    ex.multilevel = coarse_to_fine(ex.p, a.scene.mesh, a.quiet);
    if (!ex.multilevel.start.empty()) ex.p.meshes->start = ex.multilevel.start;
  }
  solver::Hooks hooks;
  const int vertices = ex.p.meshes->reference.mesh.num_vertices();
  solver::Checkpoint resumed;
  if (!a.resume.empty()) {
    resumed = io::read_checkpoint(a.resume + "/checkpoint.bin", vertices);
    if (resumed.method != solver::method_name(o.method))
      throw InputError(a.resume + "/checkpoint.bin: written by solver '" + resumed.method + "', the config names '" +
                       std::string(solver::method_name(o.method)) + "'");
    hooks.resume = &resumed;
    ex.earlier_history = history_rows(a.resume + "/history.csv");
  }
  std::filesystem::create_directories(dir);
  hooks.checkpoint = [path = dir + "/checkpoint.bin", vertices](const solver::Checkpoint& c) {
    io::write_checkpoint(path, c, vertices);
  };
  ProgressLine progress(a.quiet, a.verbose);
  hooks.progress = std::ref(progress);
  hooks.status = [&progress](const std::string& line) { progress.status(line); };
  ex.prepare_time = seconds_since(start);
  ex.result = solver::solve(*ex.p.model, ex.p.meshes->start, o, hooks);
  adopt_result_mesh(ex.p, ex.result);
  certify_after_flips(*ex.p.model, ex.p.scene, ex.result, hooks.status);
  return ex;
}

void print_outcome(const Execution& ex, double write_time, const std::string& dir, const nlohmann::json& summary) {
  const solver::Result& r = ex.result;
  std::fprintf(stderr, "%s: %s (%s) after %ld iterations, %ld evaluations, %.2f s; |g|∞ = %.3e ε/µm%s%s\n",
               std::string(solver::method_name(r.method)).c_str(), r.converged ? "converged" : "NOT CONVERGED",
               r.stop_reason.c_str(), r.iterations, r.evaluations, r.wall_time, r.gnorm_inf,
               r.message.empty() ? "" : "; ", r.message.c_str());
  if (summary.contains("load")) {
    const nlohmann::json& l = summary["load"];
    std::fprintf(stderr, "load: F = %.4g pN on %d + %d patch vertices; D_A = %.4f µm, D_T = %.4f µm\n",
                 l["force_pN"].get<double>(), l["patch_vertices"][0].get<int>(), l["patch_vertices"][1].get<int>(),
                 l["axial_diameter"].get<double>(), l["transverse_diameter"].get<double>());
  }
  if (summary.contains("regularisation")) {
    const nlohmann::json& g = summary["regularisation"];
    std::fprintf(stderr,
                 "fluid membrane: %d lbfgs cycles on normal frames, %d edge flips; smallest triangle angle %.1f° "
                 "(start %.1f°); tangential |g|inf %.3e ε/µm and the rigid-mode part %.1e ε/µm are not part of "
                 "the stop rule\n",
                 g["cycles"].get<int>(), g["edge_flips"].get<int>(), g["min_angle_end_deg"].get<double>(),
                 g["min_angle_start_deg"].get<double>(),
                 g["full_gradient_inf_norm"].is_null() ? NAN : g["full_gradient_inf_norm"].get<double>(),
                 g["rigid_mode_residual"].is_null() ? NAN : g["rigid_mode_residual"].get<double>());
  }
  if (r.stability.computed) {
    const solver::Stability& st = r.stability;
    std::fprintf(stderr, "stability: %s; lowest eigenvalues", st.verdict.c_str());
    for (double l : st.lowest) std::fprintf(stderr, " %.4g", l);
    std::fprintf(stderr, " ε/µm² (tolerance %.2g; %d rigid modes removed%s; %.2f s)\n", st.tolerance,
                 st.rigid_modes_removed, st.held.empty() ? "" : ", A and V held", st.wall_time);
    for (const solver::Escape& e : r.escapes)
      std::fprintf(stderr, "escape from a saddle (λ = %.4g ε/µm²): E %.10g → %.10g ε, step %.3g µm, %ld evaluations\n",
                   e.eigenvalue, e.energy_before, e.energy_after, e.step, e.evaluations);
  }
  // Where the process's time went, so that the part outside the solver stays in view (README, speed).
  char coarse[48] = "";  // solver.multilevel: the coarse solves are part of the preparation
  if (!ex.multilevel.stages.empty())
    std::snprintf(coarse, sizeof coarse, " (coarse levels %.3f s)", ex.multilevel.wall_time);
  std::fprintf(stderr, "time: prepare %.3f s%s, solve %.3f s, certificate %.3f s, write %.3f s\n", ex.prepare_time,
               coarse, r.wall_time, r.stability.computed ? r.stability.wall_time : 0.0, write_time);
  std::fprintf(stderr, "results in %s (summary.json, final.ply, final.vtp, history.csv, shape.png)\n", dir.c_str());
}

}  // namespace

int run(const RunArgs& a) {
  std::string dir = a.resume;
  if (dir.empty()) dir = io::run_folder(load(a.scene), a.out);
  Execution ex = execute(a, a.solver, dir);
  const auto written = std::chrono::steady_clock::now();
  nlohmann::json extra;
  if (ex.p.scene.solver.multilevel) extra["multilevel"] = multilevel_json(ex.multilevel);
  const nlohmann::json summary =
      io::write_run(dir, ex.p.scene, *ex.p.model, ex.result, a.plot, ex.earlier_history, extra);
  if (!a.quiet) print_outcome(ex, seconds_since(written), dir, summary);
  return run_exit_code(ex.result);
}

namespace {

// RMS and largest vertex distance between two shapes on the same mesh after the best rigid
// alignment of b onto a (Kabsch).
std::pair<double, double> aligned_distance(const std::vector<double>& a, const std::vector<double>& b) {
  const int n = static_cast<int>(a.size() / 3);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> A(a.data(), n, 3), B(b.data(), n, 3);
  const Eigen::RowVector3d ca = A.colwise().mean(), cb = B.colwise().mean();
  const Eigen::MatrixXd P = A.rowwise() - ca, Q = B.rowwise() - cb;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Q.transpose() * P, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() > 0 ? 1 : -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  const Eigen::MatrixXd diff = (Q * R.transpose()) - P;
  const Eigen::VectorXd d = diff.rowwise().norm();
  return {std::sqrt(d.squaredNorm() / n), d.maxCoeff()};
}

}  // namespace

int compare(const CompareArgs& a) {
  std::vector<Execution> runs;
  std::vector<nlohmann::json> summaries;
  const config::Scene s = load(a.run.scene);
  const std::string base = io::run_folder(s, a.run.out);
  for (const std::string& method : {a.first, a.second}) {
    runs.push_back(execute(a.run, method, base + "/" + method));
    summaries.push_back(
        io::write_run(base + "/" + method, runs.back().p.scene, *runs.back().p.model, runs.back().result, a.run.plot));
    if (interrupt_requested()) return kInterrupted;
  }
  const auto [rms, worst] = aligned_distance(runs[0].result.x, runs[1].result.x);
  const auto &s0 = summaries[0], &s1 = summaries[1];
  std::printf("%-22s %16s %16s %12s\n", "", a.first.c_str(), a.second.c_str(), "rel. diff");
  // Global observables are judged relatively (1e-3); thicknesses, which move by a few nm between
  // the nearly degenerate minima, absolutely (10 nm, the scale of the RMS criterion).
  double worst_rel = 0, worst_thickness = 0;
  auto row = [&](const std::string& name, double x, double y, int kind) {
    const double rel = std::abs(y - x) / std::max(std::abs(x), 1e-300);
    if (kind == 1) worst_rel = std::max(worst_rel, rel);
    if (kind == 2) worst_thickness = std::max(worst_thickness, std::abs(y - x));
    std::printf("%-22s %16.8g %16.8g %12.2e\n", name.c_str(), x, y, rel);
  };
  row("energy [ε]", s0["energy"]["total"], s1["energy"]["total"], 0);
  for (const char* k : {"area", "volume", "reduced_volume", "delta_a", "delta_a_prime", "diameter", "asphericity"})
    row(k, s0["measures"][k], s1["measures"][k], 1);
  for (const char* k : {"h_min", "h_max"}) row(k, s0["measures"][k], s1["measures"][k], 2);
  std::printf("%-22s %16ld %16ld %12.1f×\n", "iterations", runs[0].result.iterations, runs[1].result.iterations,
              double(runs[1].result.iterations) / std::max(runs[0].result.iterations, 1L));
  std::printf("%-22s %16ld %16ld %12.1f×\n", "evaluations", runs[0].result.evaluations, runs[1].result.evaluations,
              double(runs[1].result.evaluations) / std::max(runs[0].result.evaluations, 1L));
  std::printf("%-22s %16.3f %16.3f %12.1f×\n", "wall time [s]", runs[0].result.wall_time, runs[1].result.wall_time,
              runs[1].result.wall_time / std::max(runs[0].result.wall_time, 1e-9));
  std::printf("shape distance after rigid alignment: RMS %.2f nm, max %.2f nm\n", rms * 1e3, worst * 1e3);
  // The landscape has many nearly degenerate minima: sameness is judged by
  // observables and shape distance, never bit-wise.
  const bool same = worst_rel <= 1e-3 && worst_thickness <= 0.010 && rms <= 0.010;
  std::printf(
      "%s: observables agree to %.1e relative (limit 1e-3), thicknesses to %.1f nm (limit 10 nm), "
      "RMS %.1f nm (limit 10 nm); never judged bit-wise (nearly degenerate minima)\n",
      same ? "SAME EQUILIBRIUM" : "DIFFERENT", worst_rel, worst_thickness * 1e3, rms * 1e3);
  const nlohmann::json out = {{"first", a.first},
                              {"second", a.second},
                              {"rms_distance", rms},
                              {"max_distance", worst},
                              {"worst_observable_rel", worst_rel},
                              {"worst_thickness_difference", worst_thickness},
                              {"same", same},
                              {"units", "µm"}};
  write_file_atomic(base + "/compare.json", out.dump(2) + "\n");
  std::printf("run folders: %s/%s, %s/%s\n", base.c_str(), a.first.c_str(), base.c_str(), a.second.c_str());
  const bool converged = runs[0].result.converged && runs[1].result.converged;
  return !converged ? kNotConverged : same ? kOk : kCheckFailed;
}

}  // namespace rbc::app
