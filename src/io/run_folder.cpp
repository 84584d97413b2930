#include "io/run_folder.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/shape_measures.h"
#include "analysis/stretch_measures.h"
#include "energy/load_patches.h"
#include "energy/measures.h"
#include "mesh/cgal_tools.h"
#include "mesh/mesh_io.h"
#include "mesh/mesh_quality.h"
#include "util/atomic_file.h"
#include "util/share_dir.h"
#include "util/threads.h"
#include "util/version.h"

namespace rbc::io {
namespace fs = std::filesystem;

std::string run_folder(const config::Scene& s, const std::string& out_option) {
  return output_folder(s.name, s.output_dir, out_option);
}

std::string output_folder(const std::string& name, const std::string& configured, const std::string& out_option) {
  if (!out_option.empty()) return out_option;
  if (!configured.empty()) return configured;
  const fs::path cwd = fs::weakly_canonical(fs::current_path());
  const fs::path src = fs::weakly_canonical(RBC_SOURCE_DIR);
  const auto rel = cwd.lexically_relative(src);
  const bool inside = !rel.empty() && *rel.begin() != "..";
  if (inside) {
    const char* tmp = std::getenv("TMPDIR");
    return (fs::path(tmp ? tmp : "/tmp") / "rbcshape" / name).string();
  }
  return (fs::path("out") / name).string();
}

namespace {

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string history_csv(const energy::Model& model, const solver::Result& r, const std::string& earlier) {
  std::ostringstream out;
  out.precision(12);
  out << "# units: energy ε, length µm, gradient ε/µm; time: verlet τ, minimisers wall seconds\n";
  out << "iteration,evaluations,time,energy";
  for (const auto& t : model.terms()) out << ",energy_" << t->name();
  out << ",gradient_inf,area,volume,delta_a,delta_a_prime,asphericity,mean_length,mean_area,mean_curvature\n";
  out << earlier;
  for (const auto& h : r.history) {
    out << h.iteration << ',' << h.evaluations << ',' << h.time << ',' << h.energy;
    for (double e : h.per_term) out << ',' << e;
    out << ',' << h.gnorm_inf << ',' << h.area << ',' << h.volume << ',' << h.delta_a << ',' << h.delta_a_prime << ','
        << h.asphericity << ',' << h.mean_length << ',' << h.mean_area << ',' << h.mean_curvature << '\n';
  }
  return out.str();
}

}  // namespace

nlohmann::json shape_json(const analysis::ShapeClass& c) {
  return {{"class", c.family},
          {"subclass", c.subclass},
          {"spicules", c.spicules},
          {"spicule_height_um", finite_or_null(c.spicule_height)},  // medians over spicules with feet of their own
          {"spicule_base_width_um", finite_or_null(c.spicule_base_width)},
          {"spicules_measured", c.spicules_measured},
          {"concave_regions", c.concave_regions},
          {"opposite_dimples", c.opposite_dimples},
          {"cup_depth", c.cup_depth},
          {"cup_opening", c.cup_opening},
          {"crenation", c.crenation},
          {"asphericity", c.asphericity},
          {"reduced_volume", c.reduced_volume},
          {"h_max", c.h_max},
          {"h_min", c.h_min},
          {"roughness", c.roughness}};
}

nlohmann::json measures_json(const analysis::ShapeMeasures& m) {
  return {{"area", m.area},
          {"volume", m.volume},
          {"reduced_volume", m.reduced_volume},
          {"delta_a", m.delta_a},
          {"delta_a_prime", m.delta_a_prime},
          {"diameter", m.diameter},
          {"h_min", m.h_min},
          {"h_max", m.h_max},
          {"asphericity", m.asphericity_gyration},
          {"asphericity_inertia", m.asphericity_inertia},
          {"mean_length", m.mean_length},
          {"mean_area", m.mean_area},
          {"mean_curvature", m.mean_curvature},
          {"dimple_top", m.dimple_top},
          {"dimple_bottom", m.dimple_bottom},
          {"mirror_asymmetry", m.mirror_asymmetry}};
}

namespace {

energy::ContactPatches patches_of(const energy::Model& model) {
  const energy::ModelParams& p = model.params();
  return energy::contact_patches(model.reference(), p.load_axis, p.load_patch_fraction, p.load_contact_diameter);
}

// docs/model.md §12: the load and what the experiment measures of the stretched cell.
nlohmann::json load_json(const energy::Model& model, const geometry::Geometry& g) {
  const energy::ModelParams& p = model.params();
  const energy::ContactPatches patches = patches_of(model);
  auto area_of = [&](const std::vector<int>& patch) {  // Σ of the patch vertices' areas (a third of each face)
    std::vector<char> in(model.mesh().num_vertices(), 0);
    for (int v : patch) in[v] = 1;
    double a = 0;
    for (int t = 0; t < model.mesh().num_faces(); ++t)
      for (int v : model.mesh().faces()[t]) a += in[v] ? g.area(t) / 3 : 0;
    return a;
  };
  const analysis::StretchDiameters d = analysis::stretch_diameters(g.x(), p.load_axis);
  const double per_pN = 1e-12 / units::dim_info(units::Dim::Force).si_per_sim;
  return {{"force", p.load_force},
          {"force_pN", p.load_force / per_pN},
          {"axis", p.load_axis},
          {"patch_vertices", {patches.plus.size(), patches.minus.size()}},
          {"patch_area", {area_of(patches.plus), area_of(patches.minus)}},
          {"patch_separation", energy::PatchSeparation{patches.plus, patches.minus, p.load_axis}.value(g)},
          {"axial_diameter", d.axial},
          {"transverse_diameter", d.transverse}};
}

}  // namespace

nlohmann::json summary_json(const config::Scene& s, energy::Model& model, const solver::Result& r) {
  geometry::Geometry g(model.mesh());
  g.update(r.x, geometry::kAngles | geometry::kVolume);
  const analysis::ShapeMeasures m = analysis::measure_shape(g, s.model.D0, s.model.diad_smoothing);
  nlohmann::json energy = {{"total", finite_or_null(r.energy)}};
  for (std::size_t i = 0; i < model.terms().size(); ++i)
    energy[model.terms()[i]->name()] = finite_or_null(r.per_term.at(i));
  // lbfgs and newton name the preconditioner they used; the other methods use none.
  const std::string_view preconditioner =
      r.preconditioner == solver::PreconditionerKind::Auto ? "none" : solver::preconditioner_name(r.preconditioner);
  nlohmann::json out = {{"rbcshape", version()},
                        {"units",
                         "simulation: length µm, area µm², volume µm³, energy ε = 4.142e-21 J, gradient ε/µm, force "
                         "ε/µm (1 pN = 241.43 ε/µm)"},
                        {"scene", s.source},
                        {"name", s.name},
                        {"solver", solver::method_name(r.method)},
                        {"constrained", r.constrained},
                        {"vertices", model.mesh().num_vertices()},
                        {"converged", r.converged},
                        {"stop_reason", r.stop_reason},
                        {"message", r.message},
                        {"iterations", r.iterations},
                        {"evaluations", r.evaluations},
                        {"factorizations", r.factorizations},
                        {"preconditioner", preconditioner},
                        {"line_search_restarts", r.line_search_restarts},
                        {"wall_time_s", r.wall_time},
                        {"threads", {{"count", threads::chosen().threads}, {"reason", threads::chosen().reason}}},
                        {"residuals",
                         {{"gradient_inf_norm", finite_or_null(r.gnorm_inf)},
                          {"gtol", s.solver.gtol},
                          {"relative_change_global", r.e_global},
                          {"relative_change_local", r.e_local}}},
                        {"worst_limit", {{"fraction", r.worst_limit_fraction}, {"term", r.worst_limit_term}}},
                        {"pinned_edges", geometry::flat_hinges(g)},  // docs/model.md §6: edges stuck on the |θ| kink
                        // Without terms.contact deep cups and tubes may pass through themselves.
                        {"self_intersections", mesh::count_self_intersections(model.mesh(), r.x)},
                        {"shape", shape_json(analysis::classify_shape(model.mesh(), r.x))},
                        {"energy", energy},
                        {"measures", measures_json(m)}};
  if (s.model.on(energy::Property::Load)) out["load"] = load_json(model, g);
  const mesh::MeshQuality q = mesh::mesh_quality(model.mesh(), r.x);
  out["mesh_quality"] = {{"min_angle_deg", q.min_angle}, {"max_angle_deg", q.max_angle}, {"worst_face", q.worst_face}};
  if (r.regularisation.used) {  // docs/model.md §13: fluid membranes
    std::vector<double> grad(model.dimension());
    model.evaluate(r.x, grad);
    const double full = solver::inf_norm(grad);
    out["regularisation"] = {{"stop_rule",
                              "normal components: ‖n·∇U‖∞ ≤ gtol with n the vertex normals where the last cycle "
                              "started and ended, less their part along the six rigid motions as normal moves make "
                              "them (rigid_mode_residual: the mesh's net tangential force and torque; a fluid "
                              "membrane's tangential forces are discretisation artefacts); gradient_inf_norm is that"},
                             {"full_gradient_inf_norm", finite_or_null(full)},
                             {"rigid_mode_residual", finite_or_null(r.regularisation.held_residual)},
                             {"fresh_frame_cycles", r.regularisation.fresh_frames},
                             {"cycles", r.regularisation.cycles},
                             {"min_angle_start_deg", r.regularisation.min_angle_start},
                             {"min_angle_end_deg", r.regularisation.min_angle_end},
                             {"edge_flips", r.regularisation.flips},
                             {"relaxations_min_angle_before_after_deg", r.regularisation.relaxations}};
  }
  for (std::size_t i = 0; i < model.terms().size(); ++i)
    if (model.terms()[i]->property() == energy::Property::Bending)  // in units of a sphere's Helfrich energy
      out["bending"] = {{"discretisation", s.bending_discretisation},
                        {"energy_over_8pi_kb", finite_or_null(r.per_term.at(i) / (8 * M_PI * s.model.kb))}};
  if (r.kink.used)  // docs/model.md §6: the stop rule at the |θ| kink
    out["kink"] = {{"corner_hinges", r.kink.corner_hinges},
                   {"corner_threshold_rad", geometry::kCornerAngle},
                   {"subgradient_residual", finite_or_null(r.kink.subgradient_residual)},
                   {"method", r.kink.method},
                   {"smoothing_stages_rad", r.kink.smoothing},
                   {"evaluations", r.kink.evaluations},
                   {"rule", r.kink.method == "l1 split"
                                ? "Ipopt with |θ| = p + n, θ = p − n, p, n ≥ 0 at every hinge: converged "
                                  "when ‖∇L‖∞ of the exact energy ≤ gtol with each corner hinge's multiplier (clamped "
                                  "to the DIAD subgradient bound U′ D0 l) as its subgradient; gradient_inf_norm is "
                                  "‖∇L‖∞ of the split problem"
                                : "converged when ‖∇U‖∞ ≤ gtol with the DIAD subgradient s ∈ [−1, 1] at corner "
                                  "hinges taken from the last smoothed stage; gradient_inf_norm is the raw "
                                  "exact-|θ| gradient"}};
  if (r.stability.computed) out["stability"] = stability_json(r.stability);
  if (!r.escapes.empty()) {
    nlohmann::json esc = nlohmann::json::array();
    for (const solver::Escape& e : r.escapes)
      esc.push_back({{"eigenvalue", finite_or_null(e.eigenvalue)},
                     {"energy_before", finite_or_null(e.energy_before)},
                     {"energy_after", finite_or_null(e.energy_after)},
                     {"step_um", e.step},
                     {"evaluations", e.evaluations}});
    out["escapes"] = esc;
  }
  return out;
}

nlohmann::json stability_json(const solver::Stability& st) {
  auto finite = [](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(finite_or_null(x));
    return a;
  };
  nlohmann::json j = {{"lowest_eigenvalues", finite(st.lowest)},
                      {"residuals", finite(st.residuals)},
                      {"units", "ε/µm² (eigenvalues of the Hessian in simulation units)"},
                      {"lowest_eigenvalues_per_area", finite(st.lowest_per_area)},
                      {"units_per_area", "ε/µm⁴ (λ #V / A: converges under mesh refinement)"},
                      {"rigid_modes_removed", st.rigid_modes_removed},
                      {"held", st.held},
                      {"corner_hinges_held", st.corner_hinges},
                      {"corner_smoothing_rad", st.corner_smoothing},
                      {"normal_frame", st.normal_frame},
                      {"equilibrium", st.equilibrium},
                      {"is_minimum", st.is_minimum()},
                      {"verdict", st.verdict},
                      {"tolerance", finite_or_null(st.tolerance)},
                      {"difference_step_um", st.step},
                      {"method", st.method},
                      {"converged", st.converged},
                      {"iterations", st.iterations},
                      {"gradient_evaluations", st.gradient_evaluations},
                      {"wall_time_s", st.wall_time}};
  return j;
}

nlohmann::json read_summary(const std::string& run_dir) {
  std::ifstream in(fs::path(run_dir) / "summary.json");
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

nlohmann::json write_run(const std::string& dir, const config::Scene& s, energy::Model& model, const solver::Result& r,
                         bool plot, const std::string& earlier_history, const nlohmann::json& extra) {
  fs::create_directories(dir);
  const fs::path d(dir);
  write_file_atomic((d / "config.toml").string(), config::to_toml(s, false));
  write_file_atomic((d / "history.csv").string(), history_csv(model, r, earlier_history));
  mesh::write_mesh((d / "final.ply").string(), model.mesh(), r.x);

  // Per-vertex data for ParaView: mean edge curvature m (= 2H), force −∇U, energy of each term.
  const int nv = model.mesh().num_vertices();
  geometry::Geometry g(model.mesh());
  g.update(r.x, geometry::kAngles | geometry::kVolume);
  std::vector<double> curvature(nv, 0.0), count(nv, 0.0), force(3 * nv);
  for (int j = 0; j < model.mesh().num_edges(); ++j) {
    const double mj = g.angle(j) * g.length(j) / g.edge_area(j);
    for (int v : {model.mesh().edges()[j].v1, model.mesh().edges()[j].v2}) curvature[v] += mj, count[v] += 1;
  }
  for (int v = 0; v < nv; ++v) curvature[v] /= count[v];
  model.evaluate(r.x, force);
  for (double& f : force) f = -f;
  std::vector<mesh::DataArray> point = {{"curvature", 1, curvature}, {"force", 3, force}};
  for (const auto& t : model.terms()) {
    std::vector<double> e(nv, 0.0);
    t->vertex_energies(g, e);
    point.push_back({"energy_" + t->name(), 1, std::move(e)});
  }
  if (s.model.on(energy::Property::Load)) {  // +1 / −1 on the two contact patches, 0 elsewhere
    std::vector<double> patch(nv, 0.0);
    const energy::ContactPatches c = patches_of(model);
    for (int v : c.plus) patch[v] = 1;
    for (int v : c.minus) patch[v] = -1;
    point.push_back({"load_patch", 1, std::move(patch)});
  }
  // The softest mode of the stability certificate, for ParaView's "warp by vector".
  if (r.stability.computed) point.push_back({"softest_mode", 3, r.stability.softest_mode});
  std::vector<double> areas(model.mesh().num_faces());
  for (int t = 0; t < model.mesh().num_faces(); ++t) areas[t] = g.area(t);
  mesh::write_vtp((d / "final.vtp").string(), model.mesh(), r.x, point, {{"area", 1, areas}});

  nlohmann::json summary = summary_json(s, model, r);
  if (extra.is_object()) summary.update(extra);  // what the caller adds (run: the coarse-to-fine solves)
  if (plot) {
    // The picture is a convenience: a missing matplotlib must not fail a converged run.
    const std::string script = share_file("plot_shape.py");
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + (d / "final.vtp").string() + "' '" +
                            (d / "shape.png").string() + "' > /dev/null 2>&1";
    summary["picture"] = script.empty()                  ? "not made (share/rbcshape/plot_shape.py not found)"
                         : std::system(cmd.c_str()) == 0 ? "shape.png"
                                                         : "not made (needs /usr/bin/python3 with matplotlib)";
  }
  write_file_atomic((d / "summary.json").string(), summary.dump(2) + "\n");
  return summary;
}

}  // namespace rbc::io
