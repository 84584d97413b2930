#include "config/scene.h"

#include <unistd.h>

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "config/toml_file.h"
#include "energy/registry.h"
#include "util/error.h"
#include "util/version.h"

namespace rbc::config {
namespace {

using units::Dim;
using units::dim_info;
using units::DimInfo;

// ---- schema ----------------------------------------------------------------------------------
struct Context {
  std::string file;
  bool si = false;
  std::set<std::string> overridden;
  std::string where(const std::string& key, const toml::node* n) const {
    if (overridden.count(key)) return "--set " + key;
    const long line = n ? static_cast<long>(n->source().begin.line) : 0;
    return file + (line > 0 ? ":" + std::to_string(line) : "");
  }
  [[noreturn]] void fail(const std::string& key, const toml::node* n, const std::string& what) const {
    throw InputError(where(key, n) + ": key '" + key + "': " + what);
  }
};

struct Entry {
  std::string key, doc, range;
  Dim dim = Dim::None;
  std::function<void(Scene&, const toml::node&, const Context&)> read;
  std::function<std::string(const Scene&)> show;
};

std::string toml_double(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}
std::string toml_triple(const std::array<double, 3>& a) {
  // Appended piece by piece: the chained operator+ trips GCC 12's -Wrestrict false positive.
  std::string out = "[";
  out.append(toml_double(a[0])).append(", ").append(toml_double(a[1])).append(", ").append(toml_double(a[2]));
  return out.append("]");
}
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

double read_number(const std::string& key, const toml::node& n, const Context& c) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
  c.fail(key, &n, std::string("expected a number, got ") + type_name(n));
}

template <class Ref>
Entry real(std::string key, std::string doc, Dim dim, Ref ref, double lo, double hi, bool open_lo = false) {
  Entry e;
  e.key = key;
  e.doc = std::move(doc);
  e.dim = dim;
  e.range = (open_lo ? "(" : "[") + toml_double(lo) + ", " + toml_double(hi) + "]";
  e.read = [=](Scene& s, const toml::node& n, const Context& c) {
    double v;
    if (auto text = n.value_exact<std::string>()) {  // a number with its unit, "192.7 pN"
      if (dim == Dim::None || !units::parse_quantity(*text, dim, v))
        c.fail(key, &n,
               "expected a number" +
                   (dim == Dim::None ? std::string()
                                     : " or a number with one of the units " + units::accepted_units(dim)) +
                   ", got \"" + *text + "\"");
    } else {
      v = read_number(key, n, c);
      if (!std::isfinite(v)) c.fail(key, &n, "must be finite");
      if (c.si) v /= dim_info(dim).si_per_sim;
    }
    if (v < lo || v > hi || (open_lo && v == lo))
      c.fail(key, &n, "value " + toml_double(v) + " (simulation units) outside " + e.range);
    ref(s) = v;
  };
  e.show = [=](const Scene& s) { return toml_double(ref(const_cast<Scene&>(s))); };
  return e;
}

template <class Ref>
Entry integer(std::string key, std::string doc, Ref ref, long lo, long hi) {
  Entry e;
  e.key = key;
  e.doc = std::move(doc);
  e.range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  e.read = [=](Scene& s, const toml::node& n, const Context& c) {
    auto v = n.value_exact<std::int64_t>();
    if (!v) c.fail(key, &n, std::string("expected an integer, got ") + type_name(n));
    if (*v < lo || *v > hi) c.fail(key, &n, "value " + std::to_string(*v) + " outside " + e.range);
    ref(s) = static_cast<std::remove_reference_t<decltype(ref(s))>>(*v);
  };
  e.show = [=](const Scene& s) { return std::to_string(ref(const_cast<Scene&>(s))); };
  return e;
}

template <class Ref>
Entry boolean(std::string key, std::string doc, Ref ref) {
  Entry e;
  e.key = key;
  e.doc = std::move(doc);
  e.range = "true | false";
  e.read = [=](Scene& s, const toml::node& n, const Context& c) {
    auto v = n.value_exact<bool>();
    if (!v) c.fail(key, &n, std::string("expected true or false, got ") + type_name(n));
    ref(s) = *v;
  };
  e.show = [=](const Scene& s) { return std::string(ref(const_cast<Scene&>(s)) ? "true" : "false"); };
  return e;
}

/// A string, free (choices empty) or one of `choices`.
template <class Ref>
Entry word(std::string key, std::string doc, Ref ref, std::vector<std::string> choices) {
  Entry e;
  e.key = key;
  e.doc = std::move(doc);
  for (const auto& ch : choices) e.range += (e.range.empty() ? "" : " | ") + ch;
  e.read = [=](Scene& s, const toml::node& n, const Context& c) {
    auto v = n.value_exact<std::string>();
    if (!v) c.fail(key, &n, std::string("expected a string, got ") + type_name(n));
    if (!choices.empty() && std::find(choices.begin(), choices.end(), *v) == choices.end())
      c.fail(key, &n, "'" + *v + "' is not one of " + e.range);
    ref(s) = *v;
  };
  e.show = [=](const Scene& s) { return quoted(ref(const_cast<Scene&>(s))); };
  return e;
}

/// An enum spelled as one of the given words.
template <class E, class Ref, class Names = std::vector<std::pair<std::string, E>>>
Entry choice(std::string key, std::string doc, Ref ref, const Names& spelled) {
  std::vector<std::pair<std::string, E>> names;
  for (const auto& [w, v] : spelled) names.emplace_back(std::string(w), v);
  Entry e;
  e.key = key;
  e.doc = std::move(doc);
  for (const auto& [w, v] : names) e.range += (e.range.empty() ? "" : " | ") + w;
  e.read = [=](Scene& s, const toml::node& n, const Context& c) {
    auto v = n.value_exact<std::string>();
    if (!v) c.fail(key, &n, std::string("expected a string, got ") + type_name(n));
    for (const auto& [w, val] : names)
      if (w == *v) {
        ref(s) = val;
        return;
      }
    c.fail(key, &n, "'" + *v + "' is not one of " + e.range);
  };
  e.show = [=](const Scene& s) {
    for (const auto& [w, val] : names)
      if (val == ref(const_cast<Scene&>(s))) return quoted(w);
    return std::string("\"?\"");
  };
  return e;
}

// The three numbers of an array node, as written.
std::array<double, 3> read_three(const std::string& key, const toml::node& n, const Context& c) {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 3) c.fail(key, &n, "expected an array of three numbers");
  std::array<double, 3> v;
  for (int k = 0; k < 3; ++k) v[k] = read_number(key, *a->get(k), c);
  return v;
}

template <class Ref>
Entry triple(std::string key, std::string doc, Dim dim, Ref ref) {
  Entry e;
  e.key = key;
  e.doc = std::move(doc);
  e.dim = dim;
  e.range = "three numbers > 0";
  e.read = [=](Scene& s, const toml::node& n, const Context& c) {
    const std::array<double, 3> three = read_three(key, n, c);
    for (int k = 0; k < 3; ++k) {
      double v = three[k];
      if (c.si) v /= dim_info(dim).si_per_sim;
      if (!(v > 0) || !std::isfinite(v)) c.fail(key, &n, "semi-axes must be finite and > 0");
      ref(s)[k] = v;
    }
  };
  e.show = [=](const Scene& s) { return toml_triple(ref(const_cast<Scene&>(s))); };
  return e;
}

/// A direction: three numbers, not all zero, stored as the unit vector.
template <class Ref>
Entry direction(std::string key, std::string doc, Ref ref) {
  Entry e;
  e.key = key;
  e.doc = std::move(doc);
  e.range = "three numbers, not all 0 (normalised)";
  e.read = [=](Scene& s, const toml::node& n, const Context& c) {
    const std::array<double, 3> d = read_three(key, n, c);
    const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(norm > 0) || !std::isfinite(norm)) c.fail(key, &n, "a direction needs a finite, non-zero vector");
    for (int k = 0; k < 3; ++k) ref(s)[k] = d[k] / norm;
  };
  e.show = [=](const Scene& s) { return toml_triple(ref(const_cast<Scene&>(s))); };
  return e;
}

// The solver's options, described next to their struct (solver/options.h), as schema entries.
struct SolverEntries {
  std::vector<Entry>& out;
  template <class T>
  static auto field(T solver::Options::*member) {
    return [member](Scene& s) -> T& { return s.solver.*member; };
  }
  template <class T>
  void real(const char* key, const char* doc, Dim dim, T solver::Options::*m, double lo, double hi,
            bool open_lo = false) {
    out.push_back(config::real(key, doc, dim, field(m), lo, hi, open_lo));
  }
  template <class T>
  void integer(const char* key, const char* doc, T solver::Options::*m, long lo, long hi) {
    out.push_back(config::integer(key, doc, field(m), lo, hi));
  }
  void boolean(const char* key, const char* doc, bool solver::Options::*m) {
    out.push_back(config::boolean(key, doc, field(m)));
  }
  template <class E, class Names>
  void choice(const char* key, const char* doc, E solver::Options::*m, const Names& names) {
    out.push_back(config::choice<E>(key, doc, field(m), names));
  }
};

#define REF(member)        \
  [](Scene & s) -> auto& { \
    return s.member;       \
  }

const std::vector<Entry>& schema() {
  using energy::AdeKhat;
  using energy::BendingScale;
  using energy::ElementSizes;
  using energy::References;
  constexpr double big = 1e300;
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> v = {
        word("name", "scene name (names the default output folder out/<name>)", REF(name), {}),
        word("units", "units of every number in this file: simulation (l = 1 µm, ε = 4.142e-21 J, m = 1e-9 kg) or SI",
             REF(units), {"simulation", "SI"}),
        // mesh
        choice<MeshSource>("mesh.source",
                           "reference (stress-free) mesh: stress-free oblate spheroid, sphere, ellipsoid, or a file",
                           REF(mesh.source),
                           std::vector<std::pair<std::string, MeshSource>>{{"sfs", MeshSource::Sfs},
                                                                           {"sphere", MeshSource::Sphere},
                                                                           {"ellipsoid", MeshSource::Ellipsoid},
                                                                           {"file", MeshSource::File}}),
        word("mesh.file", "mesh file (.off .ply .obj) for source = file, relative to this config file", REF(mesh.file),
             {}),
        integer("mesh.level", "icosphere subdivisions: 1..7 give 42, 162, 642, 2562, 10242, 40962, 163842 vertices",
                REF(mesh.shape.level), 1, 7),
        real("mesh.area", "sfs: area of the mesh (exact, after rescaling)", Dim::Area, REF(mesh.shape.area), 0, big,
             true),
        real("mesh.reduced_volume", "sfs: reduced volume of the continuum spheroid", Dim::None,
             REF(mesh.shape.reduced_volume), 0, 1, true),
        real("mesh.radius", "sphere: radius", Dim::Length, REF(mesh.shape.radius), 0, big, true),
        triple("mesh.axes", "ellipsoid: semi-axes along x, y, z", Dim::Length, REF(mesh.shape.axes)),
        integer("mesh.remesh_vertices", "> 0: remesh isotropically (CGAL) to about this many vertices; 0: keep",
                REF(mesh.remesh_vertices), 0, 10000000),
        // start
        choice<StartShape>(
            "start.shape",
            "initial shape: the reference mesh, its radial projection onto a sphere of equal area, that "
            "sphere with the cap above start.cup_height folded inside (cup), or a file with the same connectivity",
            REF(start.shape),
            std::vector<std::pair<std::string, StartShape>>{{"reference", StartShape::Reference},
                                                            {"sphere", StartShape::Sphere},
                                                            {"cup", StartShape::Cup},
                                                            {"file", StartShape::File}}),
        real("start.cup_height",
             "cup: height of the fold plane above the sphere's centre, in radii; the cap above it is reflected "
             "through it, inside the sphere (0.38 gives reduced volume 0.55 at level 4)",
             Dim::None, REF(start.cup_height), 0, 1, true),
        word("start.file", "start mesh file for shape = file (same vertex count and faces as the reference)",
             REF(start.file), {}),
        real("start.perturb", "uniform random displacement amplitude per coordinate", Dim::Length, REF(start.perturb),
             0, big),
        integer("start.seed", "seed of the random perturbation", REF(start.seed), 0, 1L << 62),
        boolean("start.allow_self_intersection",
                "accept a start mesh that passes through itself: continuation from a shape of this model, which "
                "has no self-avoidance (summary.json reports self_intersections)",
                REF(start.allow_self_intersection)),
        // model
        choice<energy::TermForm>(
            "model.form", "what terms.X = \"on\" means: the paper's nonlinear barrier form or the classic linear form",
            REF(form),
            std::vector<std::pair<std::string, energy::TermForm>>{{"nonlinear", energy::TermForm::Nonlinear},
                                                                  {"classic", energy::TermForm::Classic}}),
        integer("model.n", "power n̂ of the nonlinear law (Eq. 17)", REF(model.n), 1, 12),
        choice<References>("model.references",
                           "per-element reference lengths/areas: each element's own in the stress-free mesh, or "
                           "the representative l0, a0 for all (docs/model.md §2)",
                           REF(model.references),
                           {{"stress_free", References::StressFree}, {"uniform", References::Uniform}}),
        choice<BendingScale>("model.bending_scale",
                             "dihedral bending reading (docs/model.md §4.2): m_c = 2π l0/a0s (8πkb on spheres), or the "
                             "literal-limit m_c = π l0/a0s with a 4x classic energy",
                             REF(model.bending_scale), {{"2pi", BendingScale::TwoPi}, {"pi", BendingScale::Pi}}),
        word("model.bending_discretisation",
             "bending on edges ([T]'s dihedral form) or on vertices (Jülicher's, converges to Helfrich's energy; "
             "classic law only); auto: dihedral with an in-plane term (spring or local_area), vertex without "
             "(docs/model.md §4.2)",
             REF(bending_discretisation), {"auto", "dihedral", "vertex"}),
        choice<AdeKhat>(
            "model.ade_khat",
            "ADE coefficients k̂ (docs/model.md §10): fixed at the limits of the reference targets ade_khat_dA0* "
            "(default: the discocyte's), Eq. 28 with "
            "this scene's limits, or hybrid (DDAD per stage, DIAD from the discocyte)",
            REF(model.ade_khat),
            {{"fixed", AdeKhat::Fixed}, {"per_stage", AdeKhat::PerStage}, {"hybrid", AdeKhat::Hybrid}}),
        real("model.ade_khat_dA0", "ΔA0 whose limits fix the DDAD k̂ under ade_khat = fixed (default: the discocyte's)",
             Dim::Area, REF(model.ade_khat_dA0), 0, big),
        real("model.ade_khat_dA0_prime",
             "ΔA0′ whose limits fix the DIAD k̂ under fixed and hybrid (default: the discocyte's)", Dim::Area,
             REF(model.ade_khat_dA0_prime), 0, big),
        real("model.D0", "leaflet separation", Dim::Length, REF(model.D0), 0, big, true),
        choice<ElementSizes>("model.element_sizes",
                             "l0, a0 of the coefficient formulas: the mesh's own (a0 = A0/#triangles, l0 its "
                             "equilateral edge: [T]'s 0.251, 0.0273 at 2562 vertices, and the same membrane at "
                             "every resolution), or model.l0 and model.a0 as given",
                             REF(model.element_sizes), {{"mesh", ElementSizes::Mesh}, {"given", ElementSizes::Given}}),
        real("model.l0", "representative spring length (coefficient formulas, uniform references)", Dim::Length,
             REF(model.l0), 0, big, true),
        real("model.a0", "representative triangle area (coefficient formulas, uniform references)", Dim::Area,
             REF(model.a0), 0, big, true),
        real("model.m0", "spontaneous edge curvature", Dim::Curvature, REF(model.m0), -big, big),
        real("model.diad_smoothing", "ϵ in |θ| ≈ √(θ²+ϵ²) − ϵ for the DIAD term, rad; 0 = exact (docs/model.md §6)",
             Dim::None, REF(model.diad_smoothing), 0, 1),
        real("model.contact_range",
             "range δ of the self-avoidance term (terms.contact); 0 = half the reference mesh's mean edge length",
             Dim::Length, REF(model.contact_range), 0, big),
        real("model.continuation",
             "fraction of each barrier limit beyond which the line-search form is the C² quadratic continuation",
             Dim::None, REF(model.continuation), 0.5, 1, true),
        // limits
        real("limits.alpha_L", "lower length ratio αL: l > αL l0, a > αL² a0, V > αL³ V0", Dim::None,
             REF(model.alpha_L), -big, big),
        real("limits.alpha_U", "upper length ratio αU: l < αU l0, a < αU² a0, V < αU³ V0, |δm| < αU", Dim::None,
             REF(model.alpha_U), -big, big),
        real("limits.beta_L", "lower area-difference ratio βL: ΔA > βL ΔA0, ΔA′ > βL ΔA0′", Dim::None,
             REF(model.beta_L), -big, big),
        real("limits.beta_U", "upper area-difference ratio βU", Dim::None, REF(model.beta_U), -big, big),
    };
    // Moduli and targets: one key each per property, from the registry.
    for (const energy::PropertyInfo& i : energy::properties()) {
      const auto m = i.modulus.member;
      v.push_back(real(
          std::string(i.modulus.key), std::string(i.modulus.doc),
          i.modulus.dim, [m](Scene & s) -> auto& { return s.model.*m; }, i.external ? -big : 0, big));
    }
    for (const energy::PropertyInfo& i : energy::properties())
      if (!i.target.key.empty()) {
        const auto m = i.target.member;
        v.push_back(real(
            std::string(i.target.key), std::string(i.target.doc),
            i.target.dim, [m](Scene & s) -> auto& { return s.model.*m; }, -big, big));
      }
    v.push_back(real("targets.reduced_volume",
                     "target reduced volume v = V0/(4π/3 R0³), R0 = √(A0/4π): sets V0 from A0 (give V0 or this, not "
                     "both; 0: V0 is the target)",
                     Dim::None, REF(target_reduced_volume), 0, 1));
    v.push_back(real("spring.x0", "classic WLC–POW: l0/lmax", Dim::None, REF(model.wlc_x0), 0, 1, true));
    v.push_back(integer("spring.q", "classic WLC–POW: exponent of the power-law repulsion", REF(model.pow_q), 1, 8));
    // The load's geometry (docs/model.md §12); its force is the registry's load.force. Naming any
    // load.* key switches terms.load on.
    v.push_back(
        direction("load.axis", "direction the two contact patches are pulled apart along", REF(model.load_axis)));
    v.push_back(real("load.patch_fraction",
                     "fraction of the vertices in each contact patch, taken furthest out along the axis on the "
                     "reference shape (0.02: about a 2 µm contact at every resolution)",
                     Dim::None, REF(model.load_patch_fraction), 0, 0.5, true));
    v.push_back(real("load.contact_diameter",
                     "> 0: each patch is instead every vertex within half this distance of the reference shape's "
                     "extreme vertex along the axis",
                     Dim::Length, REF(model.load_contact_diameter), 0, big));
    SolverEntries solver{v};
    solver::describe_options(solver);
    v.push_back(word("output.dir", "run folder; empty: out/<name> under the current directory", REF(output_dir), {}));
    for (const energy::PropertyInfo& i : energy::properties()) {
      std::vector<std::string> words = {"on", "off", "classic", "nonlinear"};
      for (energy::LawKind k : i.laws) words.emplace_back(energy::law_key(k));
      v.push_back(word(
          "terms." + std::string(i.key),
          "on (model.form), off, classic, nonlinear, or a law by name (" + std::string(energy::law_key(i.classic)) +
              " is classic, " + std::string(energy::law_key(i.nonlinear)) + " nonlinear)",
          [p = i.property](Scene & s) -> auto& { return s.terms[static_cast<int>(p)]; }, words));
    }
    return v;
  }();
  return entries;
}
#undef REF

const toml::node* find(const toml::table& t, const std::string& dotted) {
  return t.at_path(dotted).node();
}

// Applies "a.b=value" onto the table; the value is TOML, or a bare word taken as a string.
void apply_override(toml::table& t, const std::string& kv, Context& c) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + kv + ": expected KEY=VALUE");
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", value);
  }
  toml::table* cur = &t;
  std::size_t start = 0;
  for (std::size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1) {
    const std::string part = key.substr(start, dot - start);
    if (!cur->contains(part)) cur->insert_or_assign(part, toml::table{});
    cur = (*cur)[part].as_table();
    if (!cur) throw InputError("--set " + kv + ": '" + part + "' is not a table");
  }
  cur->insert_or_assign(key.substr(start), *parsed.get("v"));
  c.overridden.insert(key);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

// The known key or section closest to a misspelt one (at most 2 edits; ties go to the longer
// common prefix, so "modul" suggests "moduli", not "model"), or "".
std::string nearest(const std::string& key, const std::set<std::string>& known, const std::set<std::string>& sections) {
  auto prefix = [&key](const std::string& k) {
    std::size_t i = 0;
    while (i < key.size() && i < k.size() && key[i] == k[i]) ++i;
    return i;
  };
  std::string best;
  std::size_t best_d = 3;
  for (const auto* names : {&known, &sections})
    for (const auto& k : *names) {
      const std::size_t d = edit_distance(key, k);
      if (d < best_d || (d == best_d && !best.empty() && prefix(k) > prefix(best))) best = k, best_d = d;
    }
  return best;
}

void check_unknown(const toml::table& t, const std::string& prefix, const std::set<std::string>& known,
                   const std::set<std::string>& sections, const Context& c) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (v.is_table() && sections.count(key)) {
      check_unknown(*v.as_table(), key, known, sections, c);
      continue;
    }
    if (!known.count(key)) {
      const std::string hint = nearest(key, known, sections);
      c.fail(key, &v, "unknown key" + (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"));
    }
  }
}

Scene read_table(toml::table& t, Context& c) {
  Scene s;
  s.source = c.file;
  if (const toml::node* u = find(t, "units")) {
    auto v = u->value_exact<std::string>();
    if (!v || (*v != "simulation" && *v != "SI")) c.fail("units", u, "must be \"simulation\" or \"SI\"");
    c.si = *v == "SI";
  }
  std::set<std::string> known, sections;
  for (const Entry& e : schema()) {
    known.insert(e.key);
    if (auto dot = e.key.rfind('.'); dot != std::string::npos) sections.insert(e.key.substr(0, dot));
  }
  check_unknown(t, "", known, sections, c);
  for (const Entry& e : schema())
    if (const toml::node* n = find(t, e.key)) e.read(s, *n, c);
  if (find(t, "load") && !find(t, "terms.load")) s.terms[static_cast<int>(energy::Property::Load)] = "on";
  for (const energy::PropertyInfo& i : energy::properties()) {
    energy::LawKind law;
    energy::law_from_word(i, s.terms[static_cast<int>(i.property)], s.form, law);  // the schema checked the word
    s.model.set_law(i.property, law);
  }
  // auto: a fluid membrane (no springs, no local area) gets the bending that converges; an RBC
  // scene keeps [T]'s. Resolved here, so that a run's config.toml names the one used.
  if (s.bending_discretisation == "auto") s.bending_discretisation = s.model.fluid() ? "vertex" : "dihedral";
  s.model.bending_discretisation = s.bending_discretisation == "vertex" ? energy::BendingDiscretisation::Vertex
                                                                        : energy::BendingDiscretisation::Dihedral;
  if (s.target_reduced_volume > 0) {
    const double R0 = std::sqrt(s.model.A0 / (4 * M_PI)),
                 V0 = s.target_reduced_volume * 4.0 / 3.0 * M_PI * R0 * R0 * R0;
    // A resolved config.toml carries both, consistent; a V0 of its own is a second target.
    if (const toml::node* v0 = find(t, "targets.V0"); v0 && std::abs(s.model.V0 - V0) > 1e-9 * V0)
      c.fail("targets.V0", v0, "give targets.V0 or targets.reduced_volume, not both");
    s.model.V0 = V0;
  }
  bool any_on = false;
  for (const energy::PropertyInfo& i : energy::properties()) any_on |= s.model.on(i.property);
  if (!any_on) c.fail("terms", find(t, "terms"), "every term is off: the scene has no energy to minimise");
  for (const energy::ParamIssue& issue : energy::validate(s.model))
    c.fail(issue.key, find(t, issue.key), issue.message);
  if (s.mesh.source == MeshSource::File && s.mesh.file.empty())
    c.fail("mesh.file", find(t, "mesh.source"), "mesh.source = \"file\" needs mesh.file");
  if (s.start.shape == StartShape::File && s.start.file.empty())
    c.fail("start.file", find(t, "start.shape"), "start.shape = \"file\" needs start.file");
  // Paths in the file are relative to the file; they are kept absolute, so that the resolved
  // config.toml of a run folder (read again by `run --resume`) names the same files.
  const auto slash = c.file.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : c.file.substr(0, slash + 1);
  auto rel = [&](std::string& p, const char* key) {
    if (p.empty() || p[0] == '/') return;
    if (!c.overridden.count(key)) p = dir + p;
    if (p[0] != '/') {  // relative to the working directory (not <filesystem>: its std::quoted clashes here)
      char cwd[4096];
      if (getcwd(cwd, sizeof cwd)) p.insert(0, std::string(cwd).append("/"));
    }
  };
  rel(s.mesh.file, "mesh.file");
  rel(s.start.file, "start.file");
  return s;
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table t = parse_toml_file(path);
  Context c;
  c.file = path;
  for (const auto& kv : overrides) apply_override(t, kv, c);
  return read_table(t, c);
}

Scene default_scene(const std::vector<std::string>& overrides) {
  toml::table t;
  Context c;
  c.file = "<defaults>";
  for (const auto& kv : overrides) apply_override(t, kv, c);
  return read_table(t, c);
}

std::string to_toml(const Scene& s, bool with_docs) {
  std::ostringstream out;
  out << "# rbcshape " << version() << "\n";
  out << (with_docs
              ? "# Default scene: the paper's default parameter set (Table III bold values, docs/model.md §1.1).\n"
                "# Every number is in the units named by `units`; [unit; SI unit] is given per key.\n"
              : "# Resolved scene, every value in simulation units (l = 1 µm, ε = 4.142e-21 J, m = 1e-9 kg).\n");
  // Sections in the order they first appear in the schema, each written once (TOML forbids a
  // table twice; load.force comes from the registry, the other load.* keys do not).
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Entry*>> by_section;
  for (const Entry& e : schema()) {
    const auto dot = e.key.rfind('.');
    const std::string sec = dot == std::string::npos ? "" : e.key.substr(0, dot);
    if (!by_section.count(sec)) order.push_back(sec);
    by_section[sec].push_back(&e);
  }
  for (const std::string& sec : order)
    for (const Entry* entry : by_section[sec]) {
      const Entry& e = *entry;
      const auto dot = e.key.rfind('.');
      if (entry == by_section[sec].front() && !sec.empty()) out << "\n[" << sec << "]\n";
      if (with_docs) {
        const DimInfo d = dim_info(e.dim);
        out << "# " << e.doc;
        if (e.dim != Dim::None) out << " [" << d.sim << "; SI: " << d.si << "]";
        if (!e.range.empty()) out << "  range " << e.range;
        out << "\n";
      }
      const std::string key = dot == std::string::npos ? e.key : e.key.substr(dot + 1);
      out << key << " = " << (e.key == "units" ? std::string("\"simulation\"") : e.show(s)) << "\n";
    }
  return out.str();
}

}  // namespace rbc::config
