#include "solver/regularisation.h"

#include <chrono>
#include <memory>

#include "energy/registry.h"
#include "mesh/equiangulation.h"
#include "mesh/mesh_quality.h"
#include "mesh/tangential_relaxation.h"
#include "solver/ipopt_solver.h"
#include "solver/lbfgs.h"

namespace rbc::solver {
namespace {

// Vertex-averaging sweeps per regularisation, and cycles before giving up (docs/results/vesicles.md).
constexpr int kSweeps = 5;
constexpr int kMaxCycles = 100;

double min_angle(const mesh::TriMesh& m, const std::vector<double>& x) {
  return mesh::mesh_quality(m, x).min_angle;
}

// One minimiser run on its own model of `mesh`, in the normal frame at x with its rigid modes held,
// counted on from `evaluations` and appended to `all` (history, iterations); `held` gets the part
// of the end gradient along the held modes (what the stop rule leaves out).
Result run_on(const mesh::TriMesh& mesh, const energy::ModelParams& params, const std::vector<double>& x, Method m,
              const Options& o, const Hooks& hooks, Result& all, double& held) {
  energy::Model continued(mesh, x, params, true);
  std::optional<energy::Model> pure;
  if (m == Method::Ipopt) pure.emplace(continued.with_continuation(false));
  Problem problem(pure ? *pure : continued, x);
  problem.add_evaluations(all.evaluations);
  problem.set_normal_frame(mesh::vertex_normals(mesh, x));
  problem.hold_rigid_modes(x);
  Monitor mon(problem, o, hooks.progress);
  Result r = m == Method::Ipopt ? ipopt(problem, o, mon) : lbfgs(problem, o, hooks, mon);
  mon.finish(r);
  std::vector<double> raw(r.x.size());
  problem.model().evaluate(r.x, raw);
  held = problem.held_part(raw);
  all.evaluations = r.evaluations;
  all.iterations += r.iterations;
  all.factorizations += r.factorizations;
  all.line_search_restarts += r.line_search_restarts;
  all.history.insert(all.history.end(), r.history.begin(), r.history.end());
  return r;
}

// Moves x along the normals onto A = A0 and V = V0: Gauss–Newton on the two constraints,
// dx = −Jᵀ(JJᵀ)⁻¹c with J their normal-projected gradients. Ipopt after the lbfgs cycles starts
// from their penalty solution, which misses A0 and V0 by ~1e-4 relative; from there Ipopt's filter
// accepted steps that mend that at any cost in energy (its first moved vertices by 0.35 µm and
// the shape was lost within 20 iterations, level 4, v = 0.6). From the constraint surface it cannot.
void restore_area_and_volume(const mesh::TriMesh& mesh, const energy::ModelParams& p, std::vector<double>& x) {
  const std::vector<double> frame = mesh::vertex_normals(mesh, x);
  const std::unique_ptr<energy::GlobalMeasure> q[2] = {energy::info(energy::Property::TotalArea).make_measure(p),
                                                       energy::info(energy::Property::Volume).make_measure(p)};
  const double target[2] = {p.A0, p.V0};
  geometry::Geometry g(mesh);
  std::vector<double> J[2] = {std::vector<double>(x.size()), std::vector<double>(x.size())};
  for (int iteration = 0; iteration < 5; ++iteration) {
    g.update(x, geometry::kAreas | geometry::kVolume);
    double c[2];
    for (int k = 0; k < 2; ++k) {
      c[k] = q[k]->value(g) - target[k];
      q[k]->gradient(g, J[k]);
      for (std::size_t v = 0; v < frame.size(); v += 3) {
        const double along = J[k][v] * frame[v] + J[k][v + 1] * frame[v + 1] + J[k][v + 2] * frame[v + 2];
        for (int i = 0; i < 3; ++i) J[k][v + i] = along * frame[v + i];
      }
    }
    double G[3] = {0, 0, 0};  // JJᵀ: (0,0), (0,1), (1,1)
    for (std::size_t i = 0; i < x.size(); ++i)
      G[0] += J[0][i] * J[0][i], G[1] += J[0][i] * J[1][i], G[2] += J[1][i] * J[1][i];
    const double det = G[0] * G[2] - G[1] * G[1];
    const double y0 = (G[2] * c[0] - G[1] * c[1]) / det, y1 = (G[0] * c[1] - G[1] * c[0]) / det;
    for (std::size_t i = 0; i < x.size(); ++i) x[i] -= y0 * J[0][i] + y1 * J[1][i];
  }
}

}  // namespace

bool regularise(const energy::Model& model, const Options& o) {
  if (o.regularise != Regularise::Auto) return o.regularise == Regularise::On;
  return model.params().fluid();
}

Result solve_regularised(const energy::Model& model, const std::vector<double>& x0, const Options& o,
                         const Hooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  const int nv = model.mesh().num_vertices();
  std::vector<mesh::Face> faces = model.mesh().faces();
  std::vector<double> x = x0;
  if (hooks.resume) {
    x = hooks.resume->x;
    if (!hooks.resume->faces.empty()) faces = hooks.resume->faces;
  }
  auto mesh = std::make_unique<mesh::TriMesh>(nv, faces);
  Options cycle = o;
  cycle.min_angle_floor = kMinAngle;
  Hooks later = hooks;
  later.resume = nullptr;  // only the first cycle continues a checkpoint
  if (hooks.checkpoint)    // a checkpoint names the connectivity its x is on
    later.checkpoint = [&hooks, &faces](const Checkpoint& c) {
      Checkpoint k = c;
      k.faces = faces;
      hooks.checkpoint(k);
    };
  Result all, r;
  Regularisation report;
  report.used = true;
  report.min_angle_start = min_angle(*mesh, x);
  for (int c = 1;; ++c) {
    Hooks h = later;
    h.resume = c == 1 ? hooks.resume : nullptr;
    r = run_on(*mesh, model.params(), x, Method::Lbfgs, cycle, h, all, report.held_residual);
    report.cycles = c;
    // The angle is watched every few iterations only: a converged iterate is checked again.
    const double end_angle = min_angle(*mesh, r.x);
    if (r.converged && end_angle < kMinAngle) r.converged = false, r.stop_reason = "mesh_quality";
    // The stop rule is judged in the normals where the run ends, not where its cycle began (the
    // level-4 oblate vesicle converged in one cycle on the start spheroid's normals, with the
    // gradient 0.03 ε/µm along its own): a cycle that moved goes on in a fresh frame, unregularised,
    // until one converges where it starts.
    if (r.converged && r.iterations > 0 && c < kMaxCycles) {
      x = r.x;
      ++report.fresh_frames;
      continue;
    }
    // A cycle also ends when its frame has gone stale: normals fixed at its start no longer
    // point across the surface after a large change of shape, and progress stalls.
    const bool renew = r.stop_reason == "mesh_quality" || r.stop_reason == "stalled" || r.stop_reason == "line_search";
    if (!renew || c == kMaxCycles) break;
    x = r.x;
    report.flips += mesh::equiangulate(nv, faces, x);
    mesh = std::make_unique<mesh::TriMesh>(nv, faces);
    mesh::relax_tangentially(*mesh, x, kSweeps);
    report.flips += mesh::equiangulate(nv, faces, x);
    mesh = std::make_unique<mesh::TriMesh>(nv, faces);
    report.relaxations.push_back({end_angle, min_angle(*mesh, x)});
  }
  std::string note;
  if (o.method == Method::Ipopt && r.converged) {
    note = "lbfgs cycles: " + std::to_string(all.evaluations) + " evaluations (converged); ";
    std::vector<double> feasible = r.x;
    restore_area_and_volume(*mesh, model.params(), feasible);
    r = run_on(*mesh, model.params(), feasible, Method::Ipopt, o, later, all, report.held_residual);
  }
  report.min_angle_end = min_angle(*mesh, r.x);
  if (r.stop_reason == "mesh_quality")
    note += "the smallest triangle angle fell below " + std::to_string(static_cast<int>(kMinAngle)) +
            " degrees in each of " + std::to_string(report.cycles) +
            " cycles of minimisation, edge flips and vertex averaging (smallest angle now " +
            std::to_string(report.min_angle_end) + " degrees); ";
  r.message = note + r.message;
  r.evaluations = all.evaluations;
  r.iterations = all.iterations;
  r.factorizations = all.factorizations;
  r.line_search_restarts = all.line_search_restarts;
  r.history = std::move(all.history);
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.method = o.method;
  if (faces != model.mesh().faces()) r.faces = faces;
  r.regularisation = std::move(report);
  const std::string name(method_name(o.method));
  r.final_state = Checkpoint{name, r.iterations, r.evaluations, 0, 0, 0, 0, r.x, {}, r.x_previous, r.faces};
  if (hooks.checkpoint) hooks.checkpoint(r.final_state);
  return r;
}

}  // namespace rbc::solver
