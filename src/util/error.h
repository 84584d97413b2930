#pragma once
// One exception type for every user-facing failure: bad input files, bad config values,
// infeasible set-ups. Its message already names the file, line and key where known,
// so the CLI prints it unchanged and exits with the bad-input code.
#include <stdexcept>
#include <string>

namespace rbc {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "file:line: message" (line 0 = unknown, omitted).
inline std::string located(const std::string& file, long line, const std::string& message) {
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ").append(message);
  return out;
}

}  // namespace rbc
