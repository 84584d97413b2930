#include "config/study.h"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>

#include "config/scene.h"
#include "config/toml_file.h"
#include "util/error.h"

namespace rbc::config {
namespace {

constexpr long kMaxCases = 10000;  // each case is validated as a scene up front

// A value as TOML text, numbers in their shortest exact form (0.05, not 0.050000000000000003).
std::string value_text(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) {
    char buf[64];
    const auto end = std::to_chars(buf, buf + sizeof buf, f->get()).ptr;
    std::string s(buf, end);
    if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
    return s;
  }
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

long line_of(const toml::node* n) {
  return n ? static_cast<long>(n->source().begin.line) : 0;
}

[[noreturn]] void fail(const std::string& file, const toml::node* n, const std::string& key, const std::string& what) {
  throw InputError(located(file, line_of(n), "key '" + key + "': " + what));
}

std::string absolute(const std::string& path, const std::string& relative_to_file) {
  if (path.empty() || path[0] == '/') return path;
  const auto slash = relative_to_file.rfind('/');
  std::string p = slash == std::string::npos ? path : relative_to_file.substr(0, slash + 1) + path;
  if (p[0] != '/') {
    char cwd[4096];
    if (getcwd(cwd, sizeof cwd)) p.insert(0, std::string(cwd).append("/"));
  }
  return p;
}

// A table of overrides: "model.n" = 3 or nested [model] n = 3, both flattened to "model.n".
void flatten(const toml::table& t, const std::string& prefix, Overrides& out, std::vector<const toml::node*>& nodes) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      flatten(*sub, key, out, nodes);
    } else {
      out.emplace_back(key, value_text(v));
      nodes.push_back(&v);
    }
  }
}

// Folder-safe text of a value: 0.02 stays 0.02, "hybrid" becomes hybrid.
std::string tag(const std::string& key, const std::string& value) {
  std::string v;
  for (char c : value)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == '_') v += c;
  const auto dot = key.rfind('.');
  return (dot == std::string::npos ? key : key.substr(dot + 1)) + "=" + v;
}

bool safe_name(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && s.find('/') == std::string::npos;
}

}  // namespace

std::string override_value(const Overrides& o, const std::string& key) {
  std::string v;
  for (const auto& [k, val] : o)
    if (k == key) v = val;
  return v;
}

std::vector<std::string> set_arguments(const Overrides& o) {
  std::vector<std::string> out;
  for (const auto& [k, v] : o) out.push_back(k + "=" + v);
  return out;
}

Study load_study(const std::string& path) {
  toml::table t = parse_toml_file(path);
  Study s;
  s.source = path;
  static const std::set<std::string> known = {"name", "scene",      "out", "jobs", "threads",
                                              "plot", "start_from", "set", "grid", "case"};
  for (auto&& [k, v] : t)
    if (!known.count(std::string(k.str())))
      fail(path, &v, std::string(k.str()),
           "unknown key (a study has name, scene, out, jobs, threads, plot, start_from, [set], [grid], [[case]])");
  auto text = [&](const char* key, std::string& into) {
    if (const toml::node* n = t.get(key)) {
      auto v = n->value_exact<std::string>();
      if (!v) fail(path, n, key, "expected a string");
      into = *v;
    }
  };
  const std::string stem = path.substr(path.rfind('/') + 1);
  s.name = stem.substr(0, stem.rfind('.'));
  text("name", s.name);
  if (!safe_name(s.name)) fail(path, t.get("name"), "name", "must be a plain folder name");
  text("scene", s.scene);
  s.scene = absolute(s.scene, path);
  text("out", s.output_dir);
  s.output_dir = absolute(s.output_dir, path);
  std::string grid_start;
  text("start_from", grid_start);
  if (const toml::node* n = t.get("jobs")) {
    auto v = n->value_exact<int64_t>();
    if (!v || *v < 1 || *v > 256) fail(path, n, "jobs", "expected an integer in 1..256");
    s.jobs = static_cast<int>(*v);
  }
  if (const toml::node* n = t.get("threads")) {
    auto v = n->value_exact<int64_t>();
    if (!v || *v < 1 || *v > 256) fail(path, n, "threads", "expected an integer in 1..256");
    s.threads = static_cast<int>(*v);
  }
  if (const toml::node* n = t.get("plot")) {
    auto v = n->value_exact<bool>();
    if (!v) fail(path, n, "plot", "expected true or false");
    s.plot = *v;
  }

  Overrides common;
  std::vector<const toml::node*> common_nodes;
  if (const toml::node* n = t.get("set")) {
    if (!n->is_table()) fail(path, n, "set", "expected a table of KEY = VALUE");
    flatten(*n->as_table(), "", common, common_nodes);
  }
  std::vector<const toml::node*> case_nodes;  // for error lines, parallel to s.cases
  std::vector<std::vector<const toml::node*>> value_nodes;
  auto add_input = [&](const std::string& key) {
    if (std::find(s.inputs.begin(), s.inputs.end(), key) == s.inputs.end()) s.inputs.push_back(key);
  };

  if (const toml::node* n = t.get("case")) {
    const toml::array* cases = n->as_array();
    if (!cases) fail(path, n, "case", "expected [[case]] tables");
    for (const toml::node& c : *cases) {
      const toml::table* ct = c.as_table();
      if (!ct) fail(path, &c, "case", "expected a table");
      StudyCase sc;
      sc.set = common;
      std::vector<const toml::node*> nodes = common_nodes;
      for (auto&& [k, v] : *ct) {
        const std::string key(k.str());
        if (key == "name" || key == "start_from" || key == "scene") {
          auto str = v.value_exact<std::string>();
          if (!str) fail(path, &v, "case." + key, "expected a string");
          (key == "name" ? sc.name : key == "scene" ? sc.scene : sc.start_from) = *str;
        } else if (key == "set") {
          if (!v.is_table()) fail(path, &v, "case.set", "expected a table of KEY = VALUE");
          Overrides own;
          flatten(*v.as_table(), "", own, nodes);
          for (const auto& kv : own) add_input(kv.first);
          sc.set.insert(sc.set.end(), own.begin(), own.end());
        } else {
          fail(path, &v, "case." + key, "unknown key (a case has name, scene, start_from, set)");
        }
      }
      if (!safe_name(sc.name)) fail(path, &c, "case.name", "every case needs a name usable as a folder name");
      sc.scene = sc.scene.empty() ? s.scene : absolute(sc.scene, path);
      case_nodes.push_back(&c);
      value_nodes.push_back(nodes);
      s.cases.push_back(std::move(sc));
    }
  }

  if (const toml::node* n = t.get("grid")) {
    const toml::table* g = n->as_table();
    if (!g) fail(path, n, "grid", "expected a table of KEY = [values]");
    std::vector<std::pair<std::string, const toml::array*>> axes;
    std::vector<const toml::node*> axis_nodes;
    std::function<void(const toml::table&, const std::string&)> collect = [&](const toml::table& tt,
                                                                              const std::string& prefix) {
      for (auto&& [k, v] : tt) {
        const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (const toml::table* sub = v.as_table()) {
          collect(*sub, key);
        } else {
          const toml::array* a = v.as_array();
          if (!a || a->empty()) fail(path, &v, "grid." + key, "expected a non-empty array of values");
          axes.emplace_back(key, a);
          axis_nodes.push_back(&v);
          add_input(key);
        }
      }
    };
    collect(*g, "");
    double combinations = 1;
    for (const auto& ax : axes) combinations *= static_cast<double>(ax.second->size());
    if (combinations > kMaxCases)
      fail(path, n, "grid",
           std::to_string(static_cast<long long>(combinations)) + " combinations (at most " +
               std::to_string(kMaxCases) + " cases; split the study)");
    // Every combination; the keys in alphabetical order (toml++ keeps tables sorted), the first
    // varying slowest.
    std::vector<std::size_t> index(axes.size(), 0);
    for (long count = 0;; ++count) {
      StudyCase sc;
      sc.set = common;
      sc.scene = s.scene;
      sc.start_from = grid_start;
      std::vector<const toml::node*> nodes = common_nodes;
      char prefix[24];
      std::snprintf(prefix, sizeof prefix, "%03ld", count);
      sc.name = prefix;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const toml::node& v = *axes[a].second->get(index[a]);
        sc.set.emplace_back(axes[a].first, value_text(v));
        nodes.push_back(axis_nodes[a]);
        sc.name += "_" + tag(axes[a].first, value_text(v));
      }
      case_nodes.push_back(n);
      value_nodes.push_back(nodes);
      s.cases.push_back(std::move(sc));
      std::size_t a = axes.size();
      while (a > 0 && ++index[a - 1] == axes[a - 1].second->size()) index[--a] = 0;
      if (a == 0) break;
    }
  }
  if (s.cases.empty()) fail(path, nullptr, "grid", "the study has no cases (give [grid] or [[case]])");

  // Names unique; a case starts only from a case listed before it (so there are no cycles).
  std::set<std::string> seen;
  for (std::size_t i = 0; i < s.cases.size(); ++i) {
    const StudyCase& c = s.cases[i];
    if (!c.start_from.empty() && !seen.count(c.start_from))
      fail(path, case_nodes[i], "start_from",
           "case '" + c.name + "' starts from '" + c.start_from + "', which is not a case listed before it");
    if (!seen.insert(c.name).second) fail(path, case_nodes[i], "case.name", "two cases are named '" + c.name + "'");
    // The case as a scene: any bad key or value is reported here, with the study line.
    try {
      const auto args = set_arguments(c.set);
      if (c.scene.empty())
        default_scene(args);
      else
        load_scene(c.scene, args);
    } catch (const InputError& e) {
      long line = line_of(case_nodes[i]);
      const std::string msg = e.what();
      for (std::size_t k = 0; k < c.set.size(); ++k)
        if (msg.find("'" + c.set[k].first + "'") != std::string::npos) line = line_of(value_nodes[i][k]);
      throw InputError(located(path, line, "case '" + c.name + "': " + msg));
    }
  }
  return s;
}

}  // namespace rbc::config
