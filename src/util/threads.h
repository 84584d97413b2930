#pragma once
// How many OpenMP threads this process uses, decided once at start so that a thread never waits
// on a core another process holds. On the 2-core benchmark machine with one other busy process,
// the level-5 discocyte took 11.4 s on the default two threads against 2.3 s on one: a parallel
// loop's barrier waits for the thread that is not running.
//
// In order: OMP_NUM_THREADS (the user's word; OpenMP has read it), SLURM_CPUS_PER_TASK (the
// allocation), else the cores this process may use minus the other runnable tasks on the machine
// at start (/proc/stat procs_running, the smallest of a few samples), and at least one. Sweeps
// give each case one thread (app/sweep.cpp). The loops themselves decide by mesh size whether to
// use the threads (util/parallel.h).
#include <string>

namespace rbc::threads {

struct Choice {
  int threads = 1;
  std::string reason;  // what decided, for summary.json and the progress line
};

/// Decides and applies (omp_set_num_threads); call before any mesh's loops are set up.
Choice choose();
/// The last choice (threads 1 and an empty reason if choose() was never called).
const Choice& chosen();

}  // namespace rbc::threads
