#include "util/threads.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace rbc::threads {
namespace {

Choice& last() {
  static Choice c;
  return c;
}

int usable_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  return online > 0 ? static_cast<int>(online) : 1;
}

// Runnable tasks on the machine now, this one included (−1 if unknown).
int runnable() {
  std::ifstream in("/proc/stat");
  std::string key;
  long value = 0;
  while (in >> key) {
    if (key == "procs_running" && in >> value) return static_cast<int>(value);
    in.ignore(1 << 16, '\n');
  }
  return -1;
}

int positive(const char* s) {
  char* end = nullptr;
  const long v = s ? std::strtol(s, &end, 10) : 0;
  return end && *end == '\0' && v > 0 && v < 4096 ? static_cast<int>(v) : 0;
}

}  // namespace

Choice choose() {
  Choice c;
#if defined(_OPENMP)
  if (std::getenv("OMP_NUM_THREADS")) {
    c.threads = omp_get_max_threads();
    c.reason = "OMP_NUM_THREADS";
  } else if (const int slurm = positive(std::getenv("SLURM_CPUS_PER_TASK"))) {
    c.threads = slurm;
    c.reason = "SLURM_CPUS_PER_TASK";
  } else {
    const int cores = usable_cores();
    // A task that is runnable for a moment (this shell's parent, a monitor) is not load: the
    // smallest of three samples a millisecond apart.
    int others = -1;
    for (int k = 0; k < 3; ++k) {
      if (k) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const int r = runnable();
      if (r >= 1) others = others < 0 ? r - 1 : std::min(others, r - 1);
    }
    c.threads = std::max(1, cores - std::max(0, others));
    c.reason = std::to_string(cores) + " cores, " +
               (others < 0 ? std::string("load unknown") : std::to_string(others) + " other runnable tasks");
  }
  omp_set_num_threads(c.threads);
#else
  c.reason = "built without OpenMP";
#endif
  last() = c;
  return c;
}

const Choice& chosen() {
  return last();
}

}  // namespace rbc::threads
