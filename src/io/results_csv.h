#pragma once
// results.csv of a sweep: one row per case, from its run folder (summary.json, final.ply), so the
// table can always be rebuilt from what is on disk.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/study.h"
#include "io/run_folder.h"

namespace rbc::io {

/// What the sweep knows of a case beyond its folder.
struct CaseOutcome {
  std::string state = "pending";  // pending | done | failed | interrupted | skipped
  int exit_code = -1;             // of its last process (−1: not run by this sweep)
  std::string note;               // why it failed or was skipped
};

/// Writes `path` atomically: inputs, status, cost, every measure, energy per term, shape class.
void write_results(const std::string& path, const config::Study& study, const std::string& cases_dir,
                   const std::vector<CaseOutcome>& outcomes);

}  // namespace rbc::io
