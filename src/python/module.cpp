// `import rbcshape`: scenes, energies, measures and runs from Python, on the same code paths as
// the command line (a scene is read by config::load_scene, solved through app::prepare_scene and
// solver::solve, and summarised by io::summary_json), so the two never disagree.
#include <pybind11/stl.h>
#include <optional>

#include <map>

#include <filesystem>
#include <memory>

#include "analysis/shape_measures.h"
#include "app/prepared_scene.h"
#include "io/checkpoint_file.h"
#include "io/run_folder.h"
#include "python/conversions.h"
#include "util/error.h"
#include "util/simd.h"
#include "util/threads.h"
#include "util/version.h"

namespace rbc::python {
namespace {

// The faces of a mesh as an M×3 array of vertex indices.
py::array_t<int> faces_array(const mesh::TriMesh& m) {
  py::array_t<int> faces({py::ssize_t{m.num_faces()}, py::ssize_t{3}});
  auto f = faces.mutable_unchecked<2>();
  for (int t = 0; t < m.num_faces(); ++t)
    for (int k = 0; k < 3; ++k) f(t, k) = m.faces()[t][k];
  return faces;
}

// A scene ready to evaluate and solve; the pure-law model (what `rbcshape energy` reports
// unless --continued) is made on first use.
class Scene {
 public:
  explicit Scene(app::PreparedScene p) : p_(std::move(p)) {}

  int vertices() const { return p_.meshes->reference.mesh.num_vertices(); }
  const std::vector<double>& start() const { return p_.meshes->start; }
  app::PreparedScene& prepared() { return p_; }

  py::tuple mesh() const { return py::make_tuple(vertices_array(start()), faces_array(p_.meshes->reference.mesh)); }

  py::tuple energy(const py::object& x_in, bool continued) {
    const std::vector<double> x = coordinates(x_in);
    energy::Model& model = continued ? *p_.model : pure();
    std::vector<double> g(model.dimension());
    const energy::Evaluation e = model.evaluate(x, g);
    if (!e.feasible)
      throw InputError("energy: the coordinates are outside the limits of term '" + e.violation.term + "' at element " +
                       std::to_string(e.violation.element) + " (δ = " + std::to_string(e.violation.delta) +
                       "); the pure laws are infinite there");
    py::dict terms;
    for (std::size_t i = 0; i < model.terms().size(); ++i) terms[py::str(model.terms()[i]->name())] = e.per_term[i];
    return py::make_tuple(e.total, vertices_array(g), terms);
  }

  py::object measures(const py::object& x_in) const {
    const std::vector<double> x = coordinates(x_in);
    geometry::Geometry geo(p_.model->mesh());
    geo.update(x, geometry::kAngles | geometry::kVolume);
    const energy::ModelParams& m = p_.scene.model;
    return to_python(io::measures_json(analysis::measure_shape(geo, m.D0, m.diad_smoothing)));
  }

  std::string config() const { return config::to_toml(p_.scene, false); }

 private:
  std::vector<double> coordinates(const py::object& x) const {
    return x.is_none() ? start() : flat_coordinates(x, vertices());
  }
  energy::Model& pure() {
    if (!pure_) {
      const auto& ref = p_.meshes->reference;
      pure_ = std::make_unique<energy::Model>(ref.mesh, ref.x, p_.scene.model, /*continued=*/false);
    }
    return *pure_;
  }

  app::PreparedScene p_;
  std::unique_ptr<energy::Model> pure_;
};

Scene load_scene(const py::object& path, const py::dict& set) {
  const std::vector<std::string> overrides = overrides_of(set);
  config::Scene s = path.is_none() ? config::default_scene(overrides)
                                   : config::load_scene(py::str(path).cast<std::string>(), overrides);
  return Scene(app::prepare_scene(std::move(s)));
}

// The history rows as columns (lists), named as in history.csv.
py::dict history_columns(const solver::Result& r, const energy::Model& model) {
  std::map<std::string, std::vector<double>> c;
  for (const solver::HistoryRow& h : r.history) {
    c["iteration"].push_back(static_cast<double>(h.iteration));
    c["evaluations"].push_back(static_cast<double>(h.evaluations));
    for (auto [k, v] : {std::pair{"time", h.time},
                        {"energy", h.energy},
                        {"gradient_inf", h.gnorm_inf},
                        {"area", h.area},
                        {"volume", h.volume},
                        {"delta_a", h.delta_a},
                        {"delta_a_prime", h.delta_a_prime},
                        {"asphericity", h.asphericity},
                        {"mean_length", h.mean_length},
                        {"mean_area", h.mean_area},
                        {"mean_curvature", h.mean_curvature}})
      c[k].push_back(v);
    for (std::size_t i = 0; i < h.per_term.size(); ++i)
      c["energy_" + std::string(model.terms()[i]->name())].push_back(h.per_term[i]);
  }
  py::dict d;
  for (auto& [k, v] : c) d[py::str(k)] = v;
  return d;
}

py::object run(Scene& scene, const py::object& method, const py::object& out) {
  app::PreparedScene& p = scene.prepared();
  if (!method.is_none()) {
    const std::string name = py::str(method).cast<std::string>();
    const auto m = solver::method_named(name);
    if (!m) throw InputError("solver '" + name + "': expected lbfgs, nlopt, ipopt or verlet");
    p.scene.solver.method = *m;
  }
  const std::string dir = out.is_none() ? "" : py::str(out).cast<std::string>();
  solver::Hooks hooks;
  if (!dir.empty()) {
    std::filesystem::create_directories(dir);
    hooks.checkpoint = [path = dir + "/checkpoint.bin", n = scene.vertices()](const solver::Checkpoint& c) {
      io::write_checkpoint(path, c, n);
    };
  }
  solver::Result r;
  nlohmann::json summary;
  // A regularised fluid run may end on flipped edges: its result is described on a model of that
  // mesh, and the scene keeps its own for the next run.
  std::optional<mesh::TriMesh> flipped;
  std::optional<energy::Model> flipped_model;
  energy::Model* model = p.model.get();
  {
    py::gil_scoped_release free_python;
    // Like `rbcshape run`: the end state is certified unless the scene says otherwise.
    if (p.scene.solver.stability == solver::StabilityMode::Auto) p.scene.solver.stability = solver::StabilityMode::On;
    r = solver::solve(*p.model, p.meshes->start, p.scene.solver, hooks);
    if (!r.faces.empty()) {
      flipped.emplace(p.model->mesh().num_vertices(), r.faces);
      model = &flipped_model.emplace(*flipped, r.x, p.scene.model, true);
      app::certify_after_flips(*model, p.scene, r);
    }
    summary = dir.empty() ? io::summary_json(p.scene, *model, r) : io::write_run(dir, p.scene, *model, r, true);
  }
  py::dict d = to_python(summary);
  d["vertices"] = vertices_array(r.x);
  d["faces"] = faces_array(model->mesh());
  d["history"] = history_columns(r, *model);
  return d;
}

}  // namespace
}  // namespace rbc::python

PYBIND11_MODULE(rbcshape, m) {
  using namespace rbc::python;
  if (const std::string mismatch = rbc::simd_mismatch(); !mismatch.empty()) throw std::runtime_error(mismatch);
  m.doc() =
      "rbcshape: equilibrium shapes of red blood cells (Tan's nonlinear ADE model). Units: length µm, "
      "energy ε = 4.142e-21 J, gradient ε/µm.";
  m.attr("__version__") = rbc::version();
  rbc::threads::choose();  // as the command-line tool does: from the environment and the load at import
  // Bad input (a config key, a file, a value) carries the command line's "file:line: key: what".
  py::register_exception<rbc::InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Scene>(m, "Scene", "a scene ready to evaluate and solve (rbcshape.load_scene)")
      .def("mesh", &Scene::mesh, "(vertices N×3 of the start shape in µm, faces M×3 vertex indices)")
      .def("energy", &Scene::energy, py::arg("x") = py::none(), py::arg("continued") = false,
           "(U in ε, gradient N×3 in ε/µm, {term: energy}) at x (default: the start); pure laws, as "
           "`rbcshape energy`, unless continued=True")
      .def("measures", &Scene::measures, py::arg("x") = py::none(),
           "area, volume, reduced volume, ΔA, ΔA′, diameter, thicknesses … at x (summary.json's measures)")
      .def("config", &Scene::config, "the resolved scene as TOML (simulation units)")
      .def_property_readonly("vertices", &Scene::vertices, "number of vertices");

  m.def("load_scene", &load_scene, py::arg("path") = py::none(), py::arg("set") = py::dict(),
        "a scene from a TOML file (None: the built-in defaults), with overrides as {key: value}, "
        "e.g. set={'mesh.level': 4, 'load.force': '50 pN'}");
  m.def("run", &run, py::arg("scene"), py::arg("solver") = py::none(), py::arg("out") = py::none(),
        "solves the scene (solver: lbfgs | nlopt | ipopt | verlet; default the scene's solver.method, lbfgs "
        "unless it says otherwise) and returns summary.json's keys plus 'vertices' (N×3) and 'history' "
        "(columns of history.csv); with out=DIR also writes the run folder, picture included");
}
