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

namespace rbc::config {

/// The reference (stress-free) mesh.
struct MeshSpec {
  std::string source = "sfs";                                // sfs | sphere | ellipsoid | file
  std::string file;                                          // for source = file; relative to the config file
  int level = 4;                                             // icosphere subdivisions (1..7): 42 … 163842 vertices
  double area = 140;                                         // sfs: mesh area
  double reduced_volume = 0.94;                              // sfs: reduced volume of the continuum spheroid
  double radius = 3.3377906;                                 // sphere
  std::array<double, 3> axes{3.822692, 3.822692, 2.392029};  // ellipsoid semi-axes
  int remesh_vertices = 0;  // > 0: CGAL isotropic remeshing to about this many vertices
};

/// Where the solver starts (the reference mesh by default).
struct StartSpec {
  std::string shape = "reference";  // reference | sphere | file
  std::string file;
  double perturb = 0;  // uniform noise amplitude per coordinate
  std::int64_t seed = 1;
  bool allow_self_intersection = false;  // continuation from a self-touching shape (no self-avoidance)
};

struct SolverSpec {
  std::string method = "lbfgs";  // lbfgs | nlopt | ipopt | verlet
  double gtol = 3e-4;            // stop when ‖∇U‖∞ ≤ gtol (ε/l)
  int max_evaluations = 200000;
  int memory = 10;                                            // L-BFGS history
  long checkpoint_every = 10000;                              // iterations (verlet: steps) between checkpoints
  int precondition_every = 20;                                // iterations between preconditioner rebuilds
  std::string preconditioner = "vertex";                      // vertex (K ⊗ I₃, fast) | full (3·#V Gauss–Newton)
  bool constrain_delta_a = false;                             // ipopt: ΔA as a hard constraint too (bilayer couple)
  bool ipopt_warm_start = true;                               // ipopt: start from the L-BFGS penalty equilibrium
  int target_stages = -1;                                     // lbfgs: staged V0, ΔA0, ΔA0′ (−1 auto, 0 off)
  double dt = 2e-3, mass = 1, damping = 49.14, t_max = 1000;  // verlet (τ, m, m/τ, τ)
};

struct Scene {
  std::string source;  // the file it came from ("<defaults>" otherwise)
  std::string name = "scene";
  std::string units = "simulation";  // how the file's numbers were given: simulation | SI
  MeshSpec mesh;
  StartSpec start;
  energy::ModelParams model;
  std::array<std::string, 7> terms{"on", "on", "on", "on", "on", "on", "on"};  // on | off | classic | nonlinear
  std::string form = "nonlinear";                                              // what "on" means
  SolverSpec solver;
  std::string output_dir;  // empty: out/<name>
};

/// Reads a scene; `overrides` are "key=value" pairs applied on top of the file (value in TOML
/// syntax, or a bare word taken as a string). Throws InputError "file:line: key: what".
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
/// The defaults (MODEL §1.1, Table III bold values), with overrides applied.
Scene default_scene(const std::vector<std::string>& overrides = {});

/// The scene as TOML in simulation units. With docs: every key commented with meaning, unit and
/// range (this is `rbcshape config --defaults`). Without: the resolved config of a run.
std::string to_toml(const Scene& s, bool with_docs);

}  // namespace rbc::config
