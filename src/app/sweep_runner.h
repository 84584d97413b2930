#pragma once
// The machinery of `rbcshape sweep`, shared by the local scheduler and the MPI dispatcher: a
// study's folder, what is already on disk, and running a chosen subset of cases as child
// processes. A case is finished when its summary.json (written last, atomically) says so, so
// the disk is the only record and any number of processes may work on disjoint cases.
#include <string>
#include <vector>

#include "app/commands.h"
#include "config/study.h"
#include "io/results_csv.h"

namespace rbc::app {

class SweepRunner {
 public:
  /// Reads the study; the owner of the sweep folder (the only process, or MPI rank 0) also
  /// creates it and copies the study file there.
  explicit SweepRunner(const SweepArgs& a, bool owner = true);

  const config::Study& study() const { return study_; }
  std::string results_path() const;

  /// Every case's state from its folder: done, interrupted (resumable), failed (its process
  /// exited non-zero without a summary), missing (never run, or killed before its first
  /// checkpoint), or pending (for_running: not finished, so a sweep should run it).
  std::vector<io::CaseOutcome> scan(bool for_running) const;

  /// Runs the selected cases that are not finished, `jobs` at a time, each continuation after its
  /// start case. `tag` prefixes the progress lines (an MPI rank). Writes results.csv after every
  /// case only when `write_results` (a partial run leaves it to --collect).
  void run(std::vector<io::CaseOutcome>& out, const std::vector<bool>& selected, bool write_results,
           const std::string& tag = "");

  /// Counts and exit code over the selected cases (prints the tally unless quiet): 0 all
  /// converged, 3 some not converged or failed, 4 some interrupted or missing.
  int tally(const std::vector<io::CaseOutcome>& out, const std::vector<bool>& selected, const std::string& what) const;

  /// Rewrites results.csv from the outcomes.
  void write_results(const std::vector<io::CaseOutcome>& out) const;

  bool quiet() const { return quiet_; }
  bool interrupted() const { return interrupted_; }

 private:
  config::Study study_;
  std::string dir_, cases_, exe_;
  int jobs_ = 1;
  bool quiet_ = false, interrupted_ = false;
};

/// `rbcshape sweep --mpi`: rank 0 hands out continuation chains to the other ranks as they become
/// free; the result is the serial sweep's. Throws InputError when built without MPI.
int sweep_mpi(const SweepArgs& a);

}  // namespace rbc::app
