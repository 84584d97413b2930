// rbcshape: equilibrium shapes of red blood cells and vesicles (Tan's nonlinear ADE model).
// The only file that sees CLI11; every subcommand lives in src/app.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <malloc.h>
#include <unistd.h>
#include <string>

#include "app/commands.h"
#include "util/error.h"
#include "util/heap_pages.h"
#include "util/simd.h"
#include "util/threads.h"
#include "util/version.h"

namespace {

// OpenMP's idle threads sleep rather than spin unless the user says otherwise: between parallel
// loops libgomp's default spins 300 000 times (~3 ms) before it sleeps, and a run's serial parts
// (the gradient scatter, the factorisations) are shorter than that, so the idle thread keeps a
// core busy through the whole solve, taking it from whatever starts on the machine later.
// libgomp reads OMP_WAIT_POLICY once, while the program loads, and nothing changes it afterwards.
// (Setting it from .preinit_array, tried before, does not work: the C library's start-up, which
// runs later, resets the environment to the one the process was given; `OMP_DISPLAY_ENV=verbose`
// showed GOMP_SPINCOUNT = '300000'.) So a run that will use threads and finds the variable unset
// sets it and starts itself again, at the cost of one more process start (~15 ms).
//
// That second start also asks the C library for transparent huge pages under its heap
// (glibc.malloc.hugetlb=1, read at load too), unless GLIBC_TUNABLES already names that tunable:
// on this virtual machine a first touch costs ~11 µs a 4 kB page, and a solve touches its vectors,
// preconditioners and certificate blocks fresh. The level-4 discocyte with its certificate: 4838
// against ~2100 page faults, 0.357 against 0.333-0.351 s for the process; level 6 49 191 against
// ~4 000, 13.3-13.5 against 13.0 s. A run without threads goes on as it is: at level 4 a start
// for this alone would cost ~15 ms of the ~27 ms it saves, and every small command would pay it.
void load_time_environment(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || rbc::threads::chosen().threads < 2) return;
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  rbc::heap_pages::ask_for_next_program();
  ::execv("/proc/self/exe", argv);  // returns only if it failed: the run then goes on as it is
}

// The C library gives blocks of 128 kB and more their own mappings and returns them at free, and
// trims the heap's free top: so the vectors a solve allocates and frees again (a CHOLMOD
// transpose at each factorisation, the rank-one columns, the certificate's blocks) land on fresh
// pages each time, and on this machine, a virtual one, each first touch of a page costs ~11 µs.
// Kept in the heap instead, they are reused. The level-4 run with its certificate: 7634 against
// 4820 page faults, 0.41 against 0.38 s (solve 0.178 against 0.171 s, certificate 0.155 against
// 0.140 s; three runs each); level 5 in the solver 1.02 against 0.98 s; peak memory 1–5 % more.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest the C library accepts
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

void add_scene_options(CLI::App* cmd, rbc::app::SceneArgs& a, bool json = true) {
  cmd->add_option("scene", a.scene, "scene file (TOML); omitted: the built-in defaults (rbcshape config --defaults)");
  cmd->add_option("--set", a.overrides, "override a config key, e.g. --set mesh.level=5 (repeatable)");
  cmd->add_option("--mesh", a.mesh, "use this mesh file (.off/.ply/.obj) as the reference and start mesh");
  if (json) cmd->add_flag("--json", a.json, "machine-readable output");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rbc::app;
  if (const std::string m = rbc::simd_mismatch(); !m.empty()) {
    std::fprintf(stderr, "rbcshape: %s\n", m.c_str());
    return 2;
  }
  keep_freed_memory();
  rbc::threads::choose();  // before any mesh's loops are set up
  load_time_environment(argv);
  CLI::App app{"rbcshape: equilibrium shapes of red blood cells on triangle meshes (Tan's nonlinear ADE model)"};
  app.set_version_flag("--version", rbc::version());
  app.require_subcommand(1);

  SceneArgs coef, en, grad, cfg;
  auto* c_coef = app.add_subcommand("coefficients", "print Table II (K, limits, k̂ for n̂ = 1..3) for a parameter set");
  add_scene_options(c_coef, coef);

  bool continued = false;
  auto* c_en = app.add_subcommand("energy", "per-term energies, gradient norms and all measures of a scene's mesh");
  add_scene_options(c_en, en);

  c_en->add_flag("--continued", continued, "use the continued (line-search) laws instead of the pure barrier laws");

  double perturb = 0.01, tolerance = 1e-6;
  auto* c_grad = app.add_subcommand("check-gradient", "finite-difference and Taylor check of every active term");
  add_scene_options(c_grad, grad, /*json=*/false);

  c_grad->add_option("--perturb", perturb, "random displacement (µm) added to the mesh first")->capture_default_str();
  c_grad->add_option("--tolerance", tolerance, "largest accepted FD relative error")->capture_default_str();

  bool defaults = false;
  auto* c_cfg = app.add_subcommand("config", "print a scene resolved into simulation units, or the commented defaults");
  add_scene_options(c_cfg, cfg, /*json=*/false);

  c_cfg->add_flag("--defaults", defaults, "print the commented default scene");

  RunArgs ra;
  auto add_run_options = [](CLI::App* cmd, RunArgs& r) {
    add_scene_options(cmd, r.scene, /*json=*/false);  // results go to summary.json
    cmd->add_option("--out", r.out, "run folder (default: output.dir, else out/<name>; never the source tree)");
    cmd->add_flag("--quiet", r.quiet, "no progress line and no closing message");
    cmd->add_flag("--verbose", r.verbose, "print every history row");
    cmd->add_flag("!--no-plot", r.plot, "do not draw shape.png");
  };
  auto* c_run = app.add_subcommand("run", "find the equilibrium shape of a scene and write its run folder");
  add_run_options(c_run, ra);
  c_run->add_option("--solver", ra.solver, "lbfgs | nlopt | ipopt | verlet | newton (default: solver.method)")
      ->check(CLI::IsMember({"lbfgs", "nlopt", "ipopt", "verlet", "newton"}));
  c_run
      ->add_option("--resume", ra.resume,
                   "continue the run in this folder from its checkpoint.bin (after an interruption or a budget "
                   "stop); its config.toml is the scene")
      ->check(CLI::ExistingDirectory);

  CompareArgs ca;
  auto* c_cmp = app.add_subcommand("compare", "run two solvers on one scene and compare shapes, measures and cost");
  add_run_options(c_cmp, ca.run);
  c_cmp->add_option("--first", ca.first, "first solver")
      ->check(CLI::IsMember({"lbfgs", "nlopt", "ipopt", "verlet", "newton"}))
      ->capture_default_str();
  c_cmp->add_option("--second", ca.second, "second solver")
      ->check(CLI::IsMember({"lbfgs", "nlopt", "ipopt", "verlet", "newton"}))
      ->capture_default_str();

  SweepArgs sa;
  auto* c_sweep = app.add_subcommand(
      "sweep", "run every case of a study (grid or list of scenes) as separate processes; resumable; results.csv");
  c_sweep->add_option("study", sa.study, "study file (TOML)")->required()->check(CLI::ExistingFile);
  c_sweep->add_option("-j,--jobs", sa.jobs, "cases at a time (default: the study's jobs, else 1)")
      ->check(CLI::Range(1, 256));
  c_sweep->add_option("--out", sa.out, "sweep folder (default: the study's out, else out/<name>)");
  c_sweep->add_flag("--quiet", sa.quiet, "no progress lines");
  c_sweep->add_flag("--list", sa.list, "print every case (index, name, start case, chain) and run nothing");
  long sweep_index = -1;
  std::string sweep_shard;
  auto* o_index = c_sweep->add_option(
      "--index", sweep_index, "run only case(s) I·M … I·M+M−1 (a job-array task: --index $SLURM_ARRAY_TASK_ID)");
  c_sweep->add_option("--per-task", sa.selection.per_task, "cases per --index task (M)")
      ->check(CLI::PositiveNumber)
      ->needs(o_index)
      ->capture_default_str();
  auto* o_shard = c_sweep->add_option("--shard", sweep_shard,
                                      "run only the continuation chains of shard K of N (K/N, K = 0 … N−1)");
  o_shard->excludes(o_index);
  auto* o_collect = c_sweep->add_flag("--collect", sa.collect,
                                      "rebuild results.csv from the case folders; exit 4 while any case is missing");
  o_collect->excludes(o_index)->excludes(o_shard);
  c_sweep->add_flag("--mpi", sa.mpi, "under mpirun: rank 0 hands out continuation chains to the other ranks")
      ->excludes(o_index)
      ->excludes(o_shard)
      ->excludes(o_collect);

  std::string classify_file;
  bool classify_json = false;
  auto* c_class =
      app.add_subcommand("classify", "shape class of a mesh: stomatocyte S I-IV, discocyte, echinocyte E I-IV");
  c_class->add_option("mesh", classify_file, "mesh file (.off/.ply/.obj), e.g. a run folder's final.ply")
      ->required()
      ->check(CLI::ExistingFile);
  c_class->add_flag("--json", classify_json, "machine-readable output");

  std::string stab_dir;
  int stab_modes = 4;
  bool stab_no_plot = false;
  auto* c_stab = app.add_subcommand(
      "stability",
      "is a run's end state a minimum? its lowest Hessian eigenvalues (rigid modes removed), the softest mode "
      "(stability.json, mode.vtp, mode.png in the run folder); exit 0 minimum, 1 saddle, 3 undecided");
  c_stab->add_option("run_dir", stab_dir, "a finished run folder (config.toml, final.ply, summary.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  c_stab->add_option("--modes", stab_modes, "how many of the lowest eigenvalues")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  c_stab->add_flag("--no-plot", stab_no_plot, "do not draw mode.png");

  MeshArgs ma;
  auto* c_mesh = app.add_subcommand("mesh", "generate, remesh, check or convert a mesh");
  c_mesh->require_subcommand(1);
  auto* m_gen = c_mesh->add_subcommand("generate", "icosphere mapped to a shape");
  const std::map<std::string, rbc::mesh::Shape> shapes = {
      {"sfs", rbc::mesh::Shape::Sfs}, {"sphere", rbc::mesh::Shape::Sphere}, {"ellipsoid", rbc::mesh::Shape::Ellipsoid}};
  m_gen->add_option("--shape", ma.shape, "sfs | sphere | ellipsoid")
      ->transform(CLI::CheckedTransformer(shapes, CLI::ignore_case))
      ->default_str("sfs");
  m_gen->add_option("--level", ma.params.level, "subdivisions 1..7")->check(CLI::Range(1, 7))->capture_default_str();
  m_gen->add_option("--area", ma.params.area, "sfs: area (µm²)")->capture_default_str();
  m_gen->add_option("--reduced-volume", ma.params.reduced_volume, "sfs: reduced volume")->capture_default_str();
  m_gen->add_option("--radius", ma.params.radius, "sphere: radius (µm)")->capture_default_str();
  m_gen->add_option("--axes", ma.params.axes,
                    "ellipsoid: three semi-axes (µm)");  // a std::array: CLI11 takes its three values itself
  m_gen->add_option("-o,--output", ma.output, "output file (.off .ply .obj .vtp)")->required();
  auto* m_rem = c_mesh->add_subcommand("remesh", "isotropic remeshing (CGAL)");
  m_rem->add_option("input", ma.input)->required();
  m_rem->add_option("-o,--output", ma.output)->required();
  m_rem->add_option("--vertices", ma.vertices, "target vertex count");
  m_rem->add_option("--edge-length", ma.edge_length, "target edge length (µm)");
  m_rem->add_option("--iterations", ma.iterations)->capture_default_str();
  auto* m_chk = c_mesh->add_subcommand("check", "closed, manifold, oriented, outward, no self-intersection; quality");
  m_chk->add_option("input", ma.input)->required();
  auto* m_cnv = c_mesh->add_subcommand("convert", "convert between .off .ply .obj (and write .vtp)");
  m_cnv->add_option("input", ma.input)->required();
  m_cnv->add_option("output", ma.output)->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the usage error
    return code == 0 ? kOk : kBadInput;
  }
  try {
    if (c_coef->parsed()) return coefficients(coef);
    if (c_en->parsed()) return energy(en, continued);
    if (c_grad->parsed()) return check_gradient(grad, perturb, tolerance);
    if (c_cfg->parsed()) return config(cfg, defaults);
    if (c_run->parsed()) return run(ra);
    if (c_cmp->parsed()) return compare(ca);
    if (c_sweep->parsed()) {
      if (*o_index) sa.selection.kind = Selection::Index, sa.selection.index = sweep_index;
      if (*o_shard) sa.selection = parse_shard(sweep_shard);
      return sweep(sa);
    }
    if (c_class->parsed()) return classify(classify_file, classify_json);
    if (c_stab->parsed()) return stability(stab_dir, stab_modes, !stab_no_plot);
    for (auto* sub : {m_gen, m_rem, m_chk, m_cnv})
      if (sub->parsed()) ma.action = sub->get_name();
    return mesh(ma);
  } catch (const rbc::InputError& e) {
    std::fprintf(stderr, "rbcshape: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rbcshape: error: %s\n", e.what());
    return kBadInput;
  }
}
