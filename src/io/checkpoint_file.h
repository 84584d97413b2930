#pragma once
// checkpoint.bin of a run folder: the magic line "rbcshape checkpoint 1", one JSON header line
// (method, counts, the integrator state, vertex count, code version, units), then x, v and
// x_previous as raw little-endian doubles. Written atomically, like every output.
#include <string>

#include "solver/solver.h"

namespace rbc::io {

void write_checkpoint(const std::string& path, const solver::Checkpoint& c, int vertices);
/// Throws InputError naming the file if it is missing, truncated, or for another vertex count.
solver::Checkpoint read_checkpoint(const std::string& path, int vertices);

}  // namespace rbc::io
