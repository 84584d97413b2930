// The only code that links MPI, built as a module (rbcshape_mpi.so) that `sweep --mpi` loads at
// run time (app/mpi_link.h). It cannot be linked into rbcshape itself: Ipopt's MUMPS is Debian's
// sequential build, whose libdmumps_seq exports a stub MPI (MPI_Init and others). In one
// executable the dynamic linker binds MPI_Init to whichever library comes first, so either the
// sweep's MPI_Init reaches the stub (measured: OpenMPI then aborts, "MPI_Comm_size() called before
// MPI_INIT") or MUMPS's stub calls reach the real MPI inside every Ipopt solve. Loaded with
// RTLD_DEEPBIND, this module resolves MPI in its own dependencies, and nothing else sees them.
#include <mpi.h>
#include <time.h>

extern "C" {

int rbc_mpi_init(int* rank, int* size) {
  if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) return 1;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return 0;
}

void rbc_mpi_send(long value, int to) {
  MPI_Send(&value, 1, MPI_LONG, to, 0, MPI_COMM_WORLD);
}

// Polls with a short sleep instead of MPI_Recv, which busy-waits in OpenMPI: rank 0 waits for
// most of a sweep, and spinning would take a core from the workers (measured on 2 cores, 12
// level-4 cases: 1.73× over serial with MPI_Recv).
long rbc_mpi_recv(int* from) {
  long value = 0;
  MPI_Request request;
  MPI_Status status;
  MPI_Irecv(&value, 1, MPI_LONG, MPI_ANY_SOURCE, 0, MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, &status);
    if (done) break;
    const timespec pause{0, 2'000'000};  // 2 ms: far below a case's seconds
    nanosleep(&pause, nullptr);
  }
  *from = status.MPI_SOURCE;
  return value;
}

void rbc_mpi_barrier() {
  MPI_Barrier(MPI_COMM_WORLD);
}

int rbc_mpi_bcast(int value) {
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

void rbc_mpi_abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
}

void rbc_mpi_finalize() {
  MPI_Finalize();
}

}  // extern "C"
