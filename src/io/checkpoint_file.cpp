#include "io/checkpoint_file.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "util/atomic_file.h"
#include "util/error.h"
#include "util/version.h"

namespace rbc::io {
namespace {

constexpr const char* kMagic = "rbcshape checkpoint 1";

void append(std::string& out, const std::vector<double>& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

}  // namespace

void write_checkpoint(const std::string& path, const solver::Checkpoint& c, int vertices) {
  const nlohmann::json header = {{"method", c.method},
                                 {"iteration", c.iteration},
                                 {"evaluations", c.evaluations},
                                 {"time", c.time},
                                 {"dt", c.dt},
                                 {"good_steps", c.good_steps},
                                 {"t_window", c.t_window},
                                 {"vertices", vertices},
                                 {"x", c.x.size()},
                                 {"v", c.v.size()},
                                 {"x_previous", c.x_previous.size()},
                                 {"faces", c.faces.size()},
                                 {"rbcshape", version()},
                                 {"units", "µm, τ; doubles little-endian"}};
  std::string out = std::string(kMagic) + "\n" + header.dump() + "\n";
  append(out, c.x);
  append(out, c.v);
  append(out, c.x_previous);
  // A regularised fluid run's connectivity (int32 triples), when it is no longer the scene's.
  for (const mesh::Face& f : c.faces)
    for (int v : f) {
      const std::int32_t i = v;
      out.append(reinterpret_cast<const char*>(&i), sizeof i);
    }
  write_file_atomic(path, out);
}

solver::Checkpoint read_checkpoint(const std::string& path, int vertices) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(located(path, 0, "cannot open the checkpoint (was the run started with this folder?)"));
  std::string magic, line;
  std::getline(in, magic);
  if (magic != kMagic) throw InputError(located(path, 1, "not an rbcshape checkpoint"));
  std::getline(in, line);
  nlohmann::json h;
  try {
    h = nlohmann::json::parse(line);
  } catch (const std::exception& e) {
    throw InputError(located(path, 2, std::string("bad checkpoint header: ") + e.what()));
  }
  solver::Checkpoint c;
  try {
    if (h.at("vertices").get<int>() != vertices)
      throw InputError(located(path, 2,
                               "checkpoint is for " + std::to_string(h.at("vertices").get<int>()) +
                                   " vertices, the scene's mesh has " + std::to_string(vertices)));
    c.method = h.at("method").get<std::string>();
    c.iteration = h.at("iteration"), c.evaluations = h.at("evaluations");
    c.time = h.at("time"), c.dt = h.at("dt"), c.good_steps = h.at("good_steps"), c.t_window = h.at("t_window");
    for (auto [key, v] : {std::pair{"x", &c.x}, {"v", &c.v}, {"x_previous", &c.x_previous}}) {
      const std::size_t n = h.at(key).get<std::size_t>();
      if (n != 0 && n != 3 * static_cast<std::size_t>(vertices))
        throw InputError(located(path, 2, std::string("checkpoint array '") + key + "' has the wrong size"));
      v->resize(n);
      if (!in.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(n * sizeof(double))))
        throw InputError(located(path, 0, "checkpoint is truncated"));
    }
    c.faces.resize(h.value("faces", std::size_t{0}));
    for (mesh::Face& f : c.faces)
      for (int& v : f) {
        std::int32_t i;
        if (!in.read(reinterpret_cast<char*>(&i), sizeof i))
          throw InputError(located(path, 0, "checkpoint is truncated"));
        if (i < 0 || i >= vertices) throw InputError(located(path, 0, "checkpoint face index out of range"));
        v = i;
      }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(located(path, 2, std::string("bad checkpoint header: ") + e.what()));
  }
  if (c.x.empty()) throw InputError(located(path, 2, "checkpoint holds no coordinates"));
  return c;
}

}  // namespace rbc::io
