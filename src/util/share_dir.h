#pragma once
// Where rbcshape's data files (the plotting scripts) are: share/rbcshape beside the image that
// holds this code (the executable, or the Python module), found by walking up from the image's
// folder. The same rule holds in the build tree (build/share/rbcshape) and in an installed,
// possibly moved, prefix (P/share/rbcshape), so no path is compiled in.
#include <string>

namespace rbc {

/// The absolute path of share/rbcshape/<file>, or "" if it is not found.
std::string share_file(const std::string& file);

}  // namespace rbc
