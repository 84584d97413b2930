// Loads a scene through the installed library, evaluates its energy at the start shape and
// prints it as `rbcshape energy` does ("total <U>"), with the library's version.
#include <rbcshape.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: consumer SCENE.toml [KEY=VALUE ...]\n");
    return 2;
  }
  try {
    rbc::config::Scene s = rbc::config::load_scene(argv[1], std::vector<std::string>(argv + 2, argv + argc));
    rbc::app::PreparedScene p = rbc::app::prepare_scene(s);
    rbc::energy::Model pure(p.meshes->reference.mesh, p.meshes->reference.x, p.scene.model, false);
    const rbc::energy::Evaluation e = pure.evaluate(p.meshes->start);
    std::printf("rbcshape %s: %d vertices, total %.12g\n", rbcshape_version(), p.model->mesh().num_vertices(), e.total);
    return e.feasible ? 0 : 1;
  } catch (const rbc::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
