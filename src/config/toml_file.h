#pragma once
// A TOML file read with its syntax errors located as "file:line: what" (InputError).
#include <toml++/toml.h>

#include <string>

#include "util/error.h"

namespace rbc::config {

inline toml::table parse_toml_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(located(path, static_cast<long>(e.source().begin.line), std::string(e.description())));
  }
}

}  // namespace rbc::config
