#include "app/mpi_link.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#include "util/error.h"

namespace rbc::app {
namespace {

namespace fs = std::filesystem;

// lib/rbcshape/ beside the executable's folder: build/src/rbcshape → build/lib/rbcshape,
// P/bin/rbcshape → P/lib/rbcshape.
std::string module_path() {
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "lib" / "rbcshape" / "rbcshape_mpi.so").string();
}

template <class F>
F symbol(void* handle, const char* name) {
  void* p = ::dlsym(handle, name);
  if (!p) throw InputError(std::string("--mpi: rbcshape_mpi.so lacks ") + name + " (a module from another version?)");
  return reinterpret_cast<F>(p);
}

}  // namespace

MpiLink::MpiLink() {
  const std::string path = module_path();
  handle_ = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
  if (!handle_)
    throw InputError("--mpi: cannot load " + path + " (" + ::dlerror() +
                     "); this rbcshape was built without MPI: install libopenmpi-dev and configure with RBC_MPI=ON");
  send_ = symbol<void (*)(long, int)>(handle_, "rbc_mpi_send");
  recv_ = symbol<long (*)(int*)>(handle_, "rbc_mpi_recv");
  barrier_ = symbol<void (*)()>(handle_, "rbc_mpi_barrier");
  bcast_ = symbol<int (*)(int)>(handle_, "rbc_mpi_bcast");
  abort_ = symbol<void (*)(int)>(handle_, "rbc_mpi_abort");
  finalize_ = symbol<void (*)()>(handle_, "rbc_mpi_finalize");
  if (symbol<int (*)(int*, int*)>(handle_, "rbc_mpi_init")(&rank_, &size_) != 0)
    throw InputError("--mpi: MPI_Init failed");
}

MpiLink::~MpiLink() {
  finalize_();
}

void MpiLink::abort(int code) const {
  abort_(code);
  std::exit(code);  // MPI_Abort does not return; this keeps [[noreturn]] honest if it did
}

}  // namespace rbc::app
