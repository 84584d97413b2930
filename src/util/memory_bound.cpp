#include "util/memory_bound.h"

#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace rbc::memory {
namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

// The value of `key` (in kB) in a /proc file of "Key: value kB" lines, or −1.
double proc_kib(const char* path, const std::string& key) {
  std::ifstream in(path);
  std::string word;
  while (in >> word)
    if (word == key) {
      double kib = -1;
      in >> kib;
      return kib;
    }
  return -1;
}

// A file holding one number of bytes, or "max"; −1 when absent or unbounded.
double bytes_in(const std::string& path) {
  std::ifstream in(path);
  std::string value;
  if (!(in >> value) || value == "max") return -1;
  try {
    return std::stod(value);
  } catch (...) {
    return -1;
  }
}

// What the process's memory cgroup (a Slurm job's, a container's) still allows, in bytes, or −1:
// cgroup v2 names its path on the line "0::<path>" of /proc/self/cgroup, v1 on "<n>:memory:<path>".
double cgroup_room() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    std::string dir, limit, usage;
    if (line.rfind("0::", 0) == 0)
      dir = "/sys/fs/cgroup" + line.substr(3), limit = "/memory.max", usage = "/memory.current";
    else if (const auto at = line.find(":memory:"); at != std::string::npos)
      dir = "/sys/fs/cgroup/memory" + line.substr(at + 8), limit = "/memory.limit_in_bytes",
      usage = "/memory.usage_in_bytes";
    else
      continue;
    const double max = bytes_in(dir + limit), now = bytes_in(dir + usage);
    if (max > 0 && now >= 0) return std::max(0.0, max - now);
  }
  return -1;
}

}  // namespace

double available_gib() {
  double gib = std::max(0.0, proc_kib("/proc/meminfo", "MemAvailable:")) * 1024 / kGiB;
  if (const double room = cgroup_room(); room >= 0) gib = std::min(gib, room / kGiB);
  return gib;
}

double address_space_gib() {
  return std::max(0.0, proc_kib("/proc/self/status", "VmSize:")) * 1024 / kGiB;
}

GrowthBound::GrowthBound(double gib) {
  rlimit lim{};
  if (gib <= 0 || getrlimit(RLIMIT_AS, &lim) != 0) return;
  const double limit = address_space_gib() + gib;
  const auto bytes = static_cast<unsigned long long>(limit * kGiB);
  if (lim.rlim_cur != RLIM_INFINITY && lim.rlim_cur <= bytes) return;  // a tighter limit is already set
  old_soft_ = lim.rlim_cur;
  lim.rlim_cur = lim.rlim_max == RLIM_INFINITY ? bytes : std::min<unsigned long long>(bytes, lim.rlim_max);
  if (setrlimit(RLIMIT_AS, &lim) != 0) return;
  limit_gib_ = static_cast<double>(lim.rlim_cur) / kGiB;
}

GrowthBound::~GrowthBound() {
  if (limit_gib_ == 0) return;
  rlimit lim{};
  getrlimit(RLIMIT_AS, &lim);
  lim.rlim_cur = old_soft_;
  setrlimit(RLIMIT_AS, &lim);
}

}  // namespace rbc::memory
