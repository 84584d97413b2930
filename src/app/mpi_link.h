#pragma once
// MPI for `sweep --mpi`, through the rbcshape_mpi module loaded at run time (app/mpi_glue.cpp
// says why it cannot be linked in): the few point-to-point calls a manager–worker sweep needs.
#include <string>

namespace rbc::app {

class MpiLink {
 public:
  /// Loads the module (lib/rbcshape/rbcshape_mpi.so beside the binary's folder) and calls
  /// MPI_Init. Throws InputError when the module is missing (built without MPI) or fails.
  MpiLink();
  ~MpiLink();  // MPI_Finalize
  MpiLink(const MpiLink&) = delete;
  MpiLink& operator=(const MpiLink&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  void send(long value, int to) const { send_(value, to); }
  long receive(int& from) const { return recv_(&from); }  // from any rank
  void barrier() const { barrier_(); }
  int broadcast(int value) const { return bcast_(value); }  // rank 0's value, on every rank
  [[noreturn]] void abort(int code) const;

 private:
  void* handle_ = nullptr;
  int rank_ = 0, size_ = 1;
  void (*send_)(long, int) = nullptr;
  long (*recv_)(int*) = nullptr;
  void (*barrier_)() = nullptr;
  int (*bcast_)(int) = nullptr;
  void (*abort_)(int) = nullptr;
  void (*finalize_)() = nullptr;
};

}  // namespace rbc::app
