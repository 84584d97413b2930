#pragma once
// A study: one base scene expanded into many cases (a grid of parameter values and/or a list of
// named cases), for `rbcshape sweep`. Every case is validated as a scene when the study is read,
// so a typo in case 97 stops the sweep before case 1 runs.
#include <string>
#include <utility>
#include <vector>

namespace rbc::config {

/// KEY=VALUE overrides, VALUE in TOML syntax (as `--set` takes them).
using Overrides = std::vector<std::pair<std::string, std::string>>;

struct StudyCase {
  std::string name;        // also its folder name under cases/
  std::string scene;       // absolute path of its scene: the study's, or the case's own
  Overrides set;           // the study's [set], then this case's own values
  std::string start_from;  // continuation: the case whose final mesh this one starts from
};

struct Study {
  std::string source;               // the study file
  std::string name;                 // default output folder name
  std::string scene;                // absolute path of the base scene ("" = built-in defaults)
  std::string output_dir;           // "out" key, absolute; empty: out/<name>
  int jobs = 1;                     // default of -j
  int threads = 1;                  // OpenMP threads per case, unless OMP_NUM_THREADS/SLURM_CPUS_PER_TASK say
  bool plot = true;                 // shape.png per case
  std::vector<std::string> inputs;  // the keys that vary between cases: results.csv columns
  std::vector<StudyCase> cases;     // explicit [[case]] entries first, then the grid
};

/// Reads and validates a study file. Throws InputError "file:line: key: what".
Study load_study(const std::string& path);

/// The value `key` is given in `o` (the last one wins, as with --set); empty if it is not set.
std::string override_value(const Overrides& o, const std::string& key);

/// The `--set` strings of a case ("key=value").
std::vector<std::string> set_arguments(const Overrides& o);

}  // namespace rbc::config
