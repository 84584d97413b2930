#pragma once
// The subcommands of `rbcshape`, free of any command-line library: cli/main.cpp parses the
// arguments (CLI11) and calls these. Each returns the process exit code.
#include <string>
#include <vector>

#include "app/sweep_plan.h"
#include "mesh/shapes.h"

namespace rbc::app {

/// Exit codes shared by every command (documented in README).
enum ExitCode { kOk = 0, kCheckFailed = 1, kBadInput = 2, kNotConverged = 3, kInterrupted = 4 };

struct SceneArgs {
  std::string scene;                   // empty: defaults
  std::vector<std::string> overrides;  // --set KEY=VALUE
  std::string mesh;                    // --mesh FILE
  bool json = false;
};

int coefficients(const SceneArgs& a);
int energy(const SceneArgs& a, bool continued);
int check_gradient(const SceneArgs& a, double perturb, double tolerance);
int config(const SceneArgs& a, bool defaults);

struct RunArgs {
  SceneArgs scene;
  std::string out;     // --out DIR
  std::string solver;  // --solver; empty: the scene's solver.method
  std::string resume;  // --resume DIR: continue the run in DIR from its checkpoint
  bool quiet = false, verbose = false, plot = true;
};
int run(const RunArgs& a);

struct CompareArgs {
  RunArgs run;
  std::string first = "lbfgs", second = "verlet";
};
int compare(const CompareArgs& a);

struct SweepArgs {
  std::string study;     // STUDY.toml
  std::string out;       // --out DIR (default: the study's out, else out/<name>)
  int jobs = 0;          // -j N (0: the study's jobs)
  Selection selection;   // --index/--per-task or --shard; default: every case
  bool list = false;     // --list: print the cases and their chains, run nothing
  bool collect = false;  // --collect: rebuild results.csv from the case folders, run nothing
  bool mpi = false;      // --mpi: rank 0 hands out chains to the other ranks
  bool quiet = false;
};
int sweep(const SweepArgs& a);

/// Shape class of a mesh file (stomatocyte / discocyte / echinocyte and subclass, with criteria).
int classify(const std::string& mesh_file, bool json);

/// The stability certificate of a finished run folder (solver/stability.h): 0 minimum, 1 saddle,
/// 3 undecided or not converged.
int stability(const std::string& run_dir, int modes, bool plot);

struct MeshArgs {
  std::string action;  // generate | remesh | check | convert
  std::string input, output;
  mesh::Shape shape = mesh::Shape::Sfs;
  mesh::ShapeParams params;
  int vertices = 0;
  double edge_length = 0;
  int iterations = 5;
};
int mesh(const MeshArgs& a);

}  // namespace rbc::app
