// `rbcshape check-gradient`: finite-difference and Taylor checks of every active term on the
// scene's mesh (optionally perturbed, since at a symmetric state many gradients vanish).
#include <cmath>
#include <cstdio>
#include <string>

#include "app/scene_input.h"
#include "energy/gradient_check.h"
#include "mesh/shapes.h"

namespace rbc::app {

int check_gradient(const SceneArgs& a, double perturb, double tolerance) {
  const config::Scene s = load(a);
  config::SceneMeshes m = build_meshes(s, a.mesh);
  if (perturb > 0) mesh::perturb(m.start, perturb, 2024);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, /*continued=*/true);
  std::printf("%-11s %14s %14s %11s %10s %13s\n", "term", "energy [ε]", "g·d", "FD rel.err", "FD step", "Taylor slope");
  bool ok = true;
  for (std::size_t t = 0; t < model.terms().size(); ++t) {
    const energy::GradientCheck c = energy::check_gradient(model, m.start, static_cast<int>(t));
    const bool pass = c.fd_rel_error < tolerance && c.taylor_ok();
    ok = ok && pass;
    const std::string slope = c.linear ? "linear" : std::to_string(c.taylor_slope).substr(0, 5);
    std::printf("%-11s %14.6e %14.6e %11.2e %10.2e %13s  %s\n", c.term.c_str(), c.energy, c.directional, c.fd_rel_error,
                c.fd_step, slope.c_str(), pass ? "ok" : "FAIL");
  }
  std::printf(
      "%s (FD tolerance %.1e; Taylor slope must be 2 ± 0.25: the remainder falls 4x per halving; a linear term "
      "(a load) has its remainder at round-off)\n",
      ok ? "all terms pass" : "SOME TERMS FAIL", tolerance);
  return ok ? kOk : kCheckFailed;
}

int config(const SceneArgs& a, bool defaults) {
  const config::Scene s = defaults ? config::default_scene(a.overrides) : load(a);
  std::printf("%s", config::to_toml(s, defaults).c_str());
  return kOk;
}

}  // namespace rbc::app
