// `rbcshape energy`: every term's energy, the gradient norms, all measures and limit margins.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/shape_measures.h"
#include "app/scene_input.h"
#include "energy/model.h"
#include "io/run_folder.h"
#include "util/version.h"

namespace rbc::app {

int energy(const SceneArgs& a, bool continued) {
  const config::Scene s = load(a);
  const config::SceneMeshes m = build_meshes(s, a.mesh);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, continued);
  std::vector<double> g(model.dimension());
  const energy::Evaluation e = model.evaluate(m.start, g);
  double ginf = 0, g2 = 0;
  for (double v : g) ginf = std::max(ginf, std::abs(v)), g2 += v * v;
  g2 = std::sqrt(g2);
  geometry::Geometry geo(model.mesh());
  geo.update(m.start, geometry::kAngles | geometry::kVolume);
  const analysis::ShapeMeasures sm = analysis::measure_shape(geo, s.model.D0, s.model.diad_smoothing);

  nlohmann::json terms = nlohmann::json::array();
  for (std::size_t i = 0; i < model.terms().size(); ++i) {
    const auto& t = *model.terms()[i];
    const energy::LimitUsage u = t.limit_usage(geo);
    terms.push_back({{"term", t.name()},
                     {"form", t.law() == energy::LawKind::Barrier ? "nonlinear" : "classic"},
                     {"law", energy::law_key(t.law())},
                     {"energy", std::isfinite(e.per_term[i]) ? nlohmann::json(e.per_term[i]) : nlohmann::json("inf")},
                     {"limit_fraction", u.fraction},
                     {"limit_element", u.element}});
  }
  const nlohmann::json measures = io::measures_json(sm);
  nlohmann::json out = {{"version", version()},
                        {"scene", s.source},
                        {"units", "simulation: length µm, energy ε = 4.142e-21 J, gradient ε/µm"},
                        {"vertices", model.mesh().num_vertices()},
                        {"laws", continued ? "continued" : "pure"},
                        {"feasible", e.feasible},
                        {"total", e.feasible ? nlohmann::json(e.total) : nlohmann::json("inf")},
                        {"gradient_inf_norm", e.feasible ? nlohmann::json(ginf) : nlohmann::json(nullptr)},
                        {"gradient_2_norm", e.feasible ? nlohmann::json(g2) : nlohmann::json(nullptr)},
                        {"terms", terms},
                        {"measures", measures}};
  if (!e.feasible)
    out["violation"] = {{"term", e.violation.term},
                        {"element", e.violation.element},
                        {"delta", e.violation.delta},
                        {"limits", {e.violation.lower, e.violation.upper}}};
  if (a.json) {
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("scene %s: %d vertices, %d faces, %d edges; %s laws\n", s.source.c_str(), model.mesh().num_vertices(),
                model.mesh().num_faces(), model.mesh().num_edges(), continued ? "continued" : "pure");
    std::printf("%-11s %-9s %18s %12s\n", "term", "form", "energy [ε]", "limit used");
    for (const auto& t : terms)
      std::printf("%-11s %-9s %18s %11.1f%%\n", t["term"].get<std::string>().c_str(),
                  t["form"].get<std::string>().c_str(),
                  t["energy"].is_number() ? std::to_string(t["energy"].get<double>()).c_str() : "inf",
                  100 * t["limit_fraction"].get<double>());
    std::printf("%-21s %18.6f\n", "total", e.total);
    if (e.feasible)
      std::printf("gradient: |g|inf = %.6e, |g|2 = %.6e ε/µm\n", ginf, g2);
    else
      std::printf("INFEASIBLE: %s element %d has δ = %.6g outside (%.6g, %.6g)\n", e.violation.term.c_str(),
                  e.violation.element, e.violation.delta, e.violation.lower, e.violation.upper);
    std::printf("measures:\n");
    for (auto it = measures.begin(); it != measures.end(); ++it)
      std::printf("  %-20s %.6f\n", it.key().c_str(), it.value().get<double>());
  }
  return e.feasible ? kOk : kCheckFailed;
}

}  // namespace rbc::app
