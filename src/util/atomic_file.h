#pragma once
// Every output file is written to a temporary beside it and renamed into place, so an
// interrupted run never leaves a half-written file that looks complete.
#include <string>

namespace rbc {

/// Writes `content` to `path` atomically (temporary + rename). Throws std::runtime_error.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace rbc
