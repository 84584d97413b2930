// `rbcshape stability RUN_DIR`: the stability certificate of a finished run, from its folder
// (config.toml, final.ply, summary.json), printed and written beside it: stability.json,
// mode.vtp (the end shape with its softest mode as a vector field) and mode.png (the shape
// displaced both ways along it).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/commands.h"
#include "app/prepared_scene.h"
#include "app/progress_line.h"
#include "io/run_folder.h"
#include "mesh/mesh_io.h"
#include "solver/stability.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/share_dir.h"
#include "util/version.h"

namespace rbc::app {

int stability(const std::string& run_dir, int modes, bool plot) {
  namespace fs = std::filesystem;
  const fs::path d(run_dir);
  for (const char* f : {"config.toml", "final.ply", "summary.json"})
    if (!fs::exists(d / f)) throw InputError(run_dir + ": no " + f + " (not a finished run folder)");
  config::Scene scene = config::load_scene((d / "config.toml").string(), {});
  const nlohmann::json summary = io::read_summary(run_dir);
  if (summary.is_null()) throw InputError((d / "summary.json").string() + ": not readable JSON");
  PreparedScene p = prepare_scene(scene);
  const mesh::Surface end = mesh::read_mesh((d / "final.ply").string());
  if (end.mesh.num_vertices() != p.meshes->reference.mesh.num_vertices())
    throw InputError((d / "final.ply").string() + ": " + std::to_string(end.mesh.num_vertices()) +
                     " vertices, the scene's mesh has " + std::to_string(p.meshes->reference.mesh.num_vertices()));
  solver::Result r;
  r.x = end.x;
  r.constrained = summary.value("constrained", false);
  r.converged = summary.value("converged", false);
  r.regularisation.used = summary.contains("regularisation");
  // A regularised run may end on flipped edges: its final.ply carries the connectivity.
  if (end.mesh.faces() != p.meshes->reference.mesh.faces()) r.faces = end.mesh.faces();
  adopt_result_mesh(p, r);
  solver::StabilityOptions so;
  so.modes = modes;
  solver::Stability st;
  {
    ProgressLine progress(/*quiet=*/false, /*verbose=*/false);  // on a terminal only
    so.progress = [&progress](const std::string& line) { progress.status(line); };
    st = solver::certify(*p.model, r, p.scene.solver, so);
  }

  std::printf("%s: %s (tolerance %.3g ε/µm²)\n", run_dir.c_str(), st.verdict.c_str(), st.tolerance);
  std::printf("  lowest eigenvalues of the Hessian (ε/µm²), %d rigid modes removed%s%s:\n", st.rigid_modes_removed,
              st.held.empty() ? "" : ", A and V held", st.normal_frame ? ", along the vertex normals" : "");
  for (std::size_t i = 0; i < st.lowest.size(); ++i)
    std::printf("  %2zu  %14.6g   (residual %.2g)\n", i + 1, st.lowest[i], st.residuals[i]);
  if (st.corner_hinges > 0)
    std::printf("  %d hinges at the |θ| corner held flat (corner smoothed over %.3g rad in the products)\n",
                st.corner_hinges, st.corner_smoothing);
  std::printf("  %s; %d iterations, %ld gradient evaluations, %.2f s%s\n", st.method.c_str(), st.iterations,
              st.gradient_evaluations, st.wall_time, st.converged ? "" : " (NOT CONVERGED)");

  nlohmann::json out = io::stability_json(st);
  out["code_version"] = version();
  out["run"] = run_dir;
  write_file_atomic((d / "stability.json").string(), out.dump(2) + "\n");
  mesh::write_vtp((d / "mode.vtp").string(), p.model->mesh(), r.x, {{"softest_mode", 3, st.softest_mode}}, {});
  std::string picture = "not asked (--no-plot)";
  if (plot) {
    const std::string script = share_file("plot_mode.py");
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + (d / "mode.vtp").string() + "' '" +
                            (d / "mode.png").string() + "' " + std::to_string(st.lowest.front()) + " > /dev/null 2>&1";
    picture = script.empty()                  ? "not made (share/rbcshape/plot_mode.py not found)"
              : std::system(cmd.c_str()) == 0 ? (d / "mode.png").string()
                                              : "not made (needs /usr/bin/python3 with matplotlib)";
  }
  std::printf("  written: %s, %s; picture: %s\n", (d / "stability.json").c_str(), (d / "mode.vtp").c_str(),
              picture.c_str());
  // As documented: 0 minimum, 1 saddle, 3 undecided (whatever made it so).
  return st.verdict == "minimum" ? kOk : st.verdict == "saddle" ? kCheckFailed : kNotConverged;
}

}  // namespace rbc::app
