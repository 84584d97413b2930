#pragma once
// A scene: which mesh, which model, which targets, which solver. Read from TOML; every value is
// converted to simulation units (l = 1 µm, ε = 4.142e-21 J, m = 1e-9 kg) on the way in, so the
// rest of the code never sees SI. One schema table (scene.cpp) is the single source of every
// key, its unit, range, default and documentation.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "energy/parameters.h"
#include "mesh/shapes.h"
#include "solver/options.h"

namespace rbc::config {

/// The reference (stress-free) mesh: generated, or read from a file.
enum class MeshSource { Sfs, Sphere, Ellipsoid, File };
struct MeshSpec {
  MeshSource source = MeshSource::Sfs;
  std::string file;  // for source = file; relative to the config file
  mesh::ShapeParams shape;
  int remesh_vertices = 0;  // > 0: CGAL isotropic remeshing to about this many vertices
};

/// Where the solver starts: the reference mesh, its projection onto a sphere, that sphere with its
/// top cap folded inside (a cup: the start of a stomatocyte), or a file.
enum class StartShape { Reference, Sphere, Cup, File };
struct StartSpec {
  StartShape shape = StartShape::Reference;
  double cup_height = 0.4;  // cup: the fold plane's height above the centre, in sphere radii
  std::string file;
  double perturb = 0;  // uniform noise amplitude per coordinate
  std::int64_t seed = 1;
  bool allow_self_intersection = false;  // continuation from a self-touching shape (no self-avoidance)
};

struct Scene {
  std::string source;  // the file it came from ("<defaults>" otherwise)
  std::string name = "scene";
  std::string units = "simulation";  // how the file's numbers were given: simulation | SI
  MeshSpec mesh;
  StartSpec start;
  energy::ModelParams model;
  // As written: on | off | classic | nonlinear | a law's name (resolved into model.law).
  std::array<std::string, energy::kPropertyCount> terms = default_terms();
  energy::TermForm form = energy::TermForm::Nonlinear;  // what "on" means
  std::string bending_discretisation = "auto";          // auto | dihedral | vertex (resolved into model)
  double target_reduced_volume = 0;                     // > 0: V0 follows from A0 (targets.reduced_volume)
  solver::Options solver;
  std::string output_dir;  // empty: out/<name>

 private:
  // "on" for every property the model has on by default, "off" for the rest.
  static std::array<std::string, energy::kPropertyCount> default_terms() {
    const energy::ModelParams defaults;
    std::array<std::string, energy::kPropertyCount> a;
    for (int i = 0; i < energy::kPropertyCount; ++i) a[i] = defaults.law[i] == energy::LawKind::Off ? "off" : "on";
    return a;
  }
};

/// Reads a scene; `overrides` are "key=value" pairs applied on top of the file (value in TOML
/// syntax, or a bare word taken as a string). Throws InputError "file:line: key: what".
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
/// The defaults (docs/model.md §1.1, Table III bold values), with overrides applied.
Scene default_scene(const std::vector<std::string>& overrides = {});

/// The scene as TOML in simulation units. With docs: every key commented with meaning, unit and
/// range (this is `rbcshape config --defaults`). Without: the resolved config of a run.
std::string to_toml(const Scene& s, bool with_docs);

}  // namespace rbc::config
