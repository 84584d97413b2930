#pragma once
// A bound on how far a process may grow while one piece of foreign code runs: Ipopt's MUMPS
// doubles its workspace whenever a factorisation runs out of it and, on an indefinite KKT matrix
// at 40 962 vertices, grew past 18 GB until the machine had no memory left. Under the bound its
// allocations fail instead, and Ipopt returns an error the caller reports.
//
// The bound is the address-space limit (RLIMIT_AS) of the whole process, raised back when the
// guard ends: while it holds, every thread's allocations count against it.

namespace rbc::memory {

/// Memory the process could still take, GiB: the kernel's MemAvailable, or what is left under its
/// memory cgroup's limit (v2 memory.max, v1 memory.limit_in_bytes) where that is tighter, as in a
/// Slurm job.
double available_gib();

/// The process's address space now, GiB (VmSize of /proc/self/status).
double address_space_gib();

class GrowthBound {
 public:
  /// Lets the address space grow by at most `gib` beyond its present size; gib ≤ 0: no bound.
  explicit GrowthBound(double gib);
  ~GrowthBound();
  GrowthBound(const GrowthBound&) = delete;
  GrowthBound& operator=(const GrowthBound&) = delete;
  /// The address-space limit in force, GiB (0: none).
  double limit_gib() const { return limit_gib_; }

 private:
  double limit_gib_ = 0;  // 0: the guard set nothing, and gives nothing back
  unsigned long long old_soft_ = 0;
};

}  // namespace rbc::memory
