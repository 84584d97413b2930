// `rbcshape coefficients`: Table II (linear moduli, limits, k̂ for n̂ = 1, 2, 3) for a parameter set.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/scene_input.h"
#include "energy/registry.h"
#include "util/units.h"

namespace rbc::app {

int coefficients(const SceneArgs& a) {
  config::Scene s = load(a);
  if (s.model.element_sizes == energy::ElementSizes::Mesh)  // the scene's mesh fixes l0, a0
    s.model = energy::with_element_sizes(s.model, config::build_meshes(s, a.mesh).reference.mesh.num_faces());
  constexpr double kEpsJ = units::kEnergy;  // Table II is printed in J
  nlohmann::json rows = nlohmann::json::array();
  if (!a.json) {
    std::printf("Nonlinear coefficients k̂ = K / r^n, r = 1 + 1/((-δL) δU)   (Eqs. 20, 27, 28)\n");
    std::printf("l0 = %.6g µm, a0 = %.6g µm² (%s)\n", s.model.l0, s.model.a0,
                s.model.element_sizes == energy::ElementSizes::Mesh ? "the mesh's own" : "as given");
    std::printf("%-11s %13s %13s %13s %10s %13s %13s %13s %13s\n", "property", "K [J]", "δL", "δU", "r", "k̂ n=1 [J]",
                "k̂ n=2 [J]", "k̂ n=3 [J]", "k̂ model [ε]");
  }
  for (const energy::PropertyInfo& i : energy::properties()) {
    if (i.external) continue;  // a load has no modulus K or limits
    const energy::Property p = i.property;
    const energy::Coefficient c = energy::coefficient(s.model, p);
    const double used = energy::nonlinear_khat(s.model, p);
    if (a.json) {
      rows.push_back({{"property", i.key},
                      {"K_J", c.K * kEpsJ},
                      {"K_eps", c.K},
                      {"lower", c.lower},
                      {"upper", c.upper},
                      {"ratio", c.ratio()},
                      {"khat_J", {c.khat(1) * kEpsJ, c.khat(2) * kEpsJ, c.khat(3) * kEpsJ}},
                      {"khat_model_eps", used}});
    } else {
      std::printf("%-11s %13.5e %13.5e %13.5e %10.5f %13.5e %13.5e %13.5e %13.5e\n", std::string(i.key).c_str(),
                  c.K * kEpsJ, c.lower, c.upper, c.ratio(), c.khat(1) * kEpsJ, c.khat(2) * kEpsJ, c.khat(3) * kEpsJ,
                  used);
    }
  }
  if (a.json) {
    std::printf("%s\n", nlohmann::json{{"n_model", s.model.n},
                                       {"l0", s.model.l0},
                                       {"a0", s.model.a0},
                                       {"units", "J and simulation (ε = 4.142e-21 J)"},
                                       {"coefficients", rows}}
                            .dump(2)
                            .c_str());
  } else {
    std::printf("(k̂ model: the coefficient this scene's nonlinear terms use, n̂ = %d, ade_khat = %s)\n", s.model.n,
                s.model.ade_khat == energy::AdeKhat::Fixed    ? "fixed"
                : s.model.ade_khat == energy::AdeKhat::Hybrid ? "hybrid"
                                                              : "per_stage");
  }
  return kOk;
}

}  // namespace rbc::app
