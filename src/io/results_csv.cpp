#include "io/results_csv.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/shape_class.h"
#include "energy/registry.h"
#include "io/run_folder.h"
#include "mesh/mesh_io.h"
#include "util/atomic_file.h"
#include "util/version.h"

namespace rbc::io {
namespace {

namespace fs = std::filesystem;

const char* kMeasures[] = {"area",           "volume",
                           "reduced_volume", "delta_a",
                           "delta_a_prime",  "diameter",
                           "h_min",          "h_max",
                           "asphericity",    "asphericity_inertia",
                           "mean_length",    "mean_area",
                           "mean_curvature", "dimple_top",
                           "dimple_bottom",  "mirror_asymmetry"};
const char* kLoad[] = {"force_pN", "axial_diameter", "transverse_diameter", "patch_separation"};

std::string csv_field(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(const nlohmann::json& j) {
  if (j.is_null()) return "NA";
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_string()) return csv_field(j.get<std::string>());
  std::ostringstream os;
  os.precision(10);
  os << j.get<double>();
  return os.str();
}

std::string value_of(const config::StudyCase& c, const std::string& key) {
  std::string v = config::override_value(c.set, key);
  if (v.empty()) return "NA";
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'')) v = v.substr(1, v.size() - 2);
  return csv_field(v);
}

}  // namespace

void write_results(const std::string& path, const config::Study& study, const std::string& cases_dir,
                   const std::vector<CaseOutcome>& outcomes) {
  std::ostringstream out;
  out << "# rbcshape " << version() << " sweep of " << study.source << "\n";
  out << "# units: length µm, area µm², volume µm³, energy ε = 4.142e-21 J, gradient ε/µm, time s;"
         " each case's resolved config is cases/<case>/config.toml\n";
  std::vector<nlohmann::json> summaries;
  for (const config::StudyCase& c : study.cases)
    summaries.push_back(read_summary((fs::path(cases_dir) / c.name).string()));
  // The load's columns only when some case has a load (they would be NA in every other study).
  bool loaded = false;
  for (const nlohmann::json& s : summaries) loaded = loaded || (s.is_object() && s.contains("load"));
  // An external term's energy column (load, contact) only when some case has that term.
  auto in_some_case = [&summaries](std::string_view key) {
    for (const nlohmann::json& s : summaries)
      if (s.is_object() && s.contains("energy") && s["energy"].contains(key)) return true;
    return false;
  };
  std::vector<std::string> terms;
  for (const energy::PropertyInfo& t : energy::properties())
    if (!t.external || in_some_case(t.key)) terms.emplace_back(t.key);
  out << "case,start_from";
  for (const auto& k : study.inputs) out << ',' << k;
  out << ",status,stop_reason,exit_code,converged,iterations,evaluations,wall_time_s,gradient_inf_norm,"
         "worst_limit_fraction,worst_limit_term,pinned_edges,self_intersections,lambda_min,is_minimum";
  for (const char* m : kMeasures) out << ',' << m;
  out << ",energy_total";
  for (const std::string& t : terms) out << ",energy_" << t;
  if (loaded)
    for (const char* l : kLoad) out << ",load_" << l;
  out << ",class,subclass,spicules,concave_regions,cup_depth,cup_opening,crenation,h_max_dimensionless,"
         "h_min_dimensionless,roughness,note\n";

  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const config::StudyCase& c = study.cases[i];
    const CaseOutcome& o = outcomes[i];
    const fs::path dir = fs::path(cases_dir) / c.name;
    const nlohmann::json& s = summaries[i];
    auto at = [&](const std::string& a, const std::string& b = "") -> nlohmann::json {
      if (!s.is_object() || !s.contains(a)) return nullptr;
      if (b.empty()) return s[a];
      return s[a].is_object() && s[a].contains(b) ? s[a][b] : nlohmann::json(nullptr);
    };
    std::string status = o.state;
    if (s.is_object() && o.state != "failed" && o.state != "skipped")
      status = at("stop_reason") == "interrupted" ? "interrupted"
               : at("converged") == true          ? "converged"
                                                  : "not_converged";
    out << csv_field(c.name) << ',' << csv_field(c.start_from);
    for (const auto& k : study.inputs) out << ',' << value_of(c, k);
    out << ',' << status << ',' << number(at("stop_reason")) << ',' << o.exit_code << ',' << number(at("converged"))
        << ',' << number(at("iterations")) << ',' << number(at("evaluations")) << ',' << number(at("wall_time_s"))
        << ',' << number(at("residuals", "gradient_inf_norm")) << ',' << number(at("worst_limit", "fraction")) << ','
        << number(at("worst_limit", "term")) << ',' << number(at("pinned_edges")) << ','
        << number(at("self_intersections"));
    // The stability certificate (solver.stability; off in sweeps unless asked): NA when not computed.
    const nlohmann::json lowest = at("stability", "lowest_eigenvalues");
    out << ',' << (lowest.is_array() && !lowest.empty() ? number(lowest[0]) : "NA") << ','
        << number(at("stability", "is_minimum"));
    for (const char* m : kMeasures) out << ',' << number(at("measures", m));
    out << ',' << number(at("energy", "total"));
    for (const std::string& t : terms) out << ',' << number(at("energy", t));
    if (loaded)
      for (const char* l : kLoad) out << ',' << number(at("load", l));
    // The class is computed here from final.ply, so a rerun of a finished sweep re-classifies.
    std::string shape = ",NA,NA,NA,NA,NA,NA,NA,NA,NA,NA";
    if (s.is_object() && fs::exists(dir / "final.ply")) {
      try {
        const mesh::Surface f = mesh::read_mesh((dir / "final.ply").string());
        const analysis::ShapeClass k = analysis::classify_shape(f.mesh, f.x);
        std::ostringstream row;
        row.precision(6);
        row << ',' << k.family << ',' << csv_field(k.subclass) << ',' << k.spicules << ',' << k.concave_regions << ','
            << k.cup_depth << ',' << k.cup_opening << ',' << k.crenation << ',' << k.h_max << ',' << k.h_min << ','
            << k.roughness;
        shape = row.str();
      } catch (const std::exception&) {
        shape = ",NA,NA,NA,NA,NA,NA,NA,NA,NA,NA";
      }
    }
    out << shape << ',' << csv_field(o.note) << '\n';
  }
  write_file_atomic(path, out.str());
}

}  // namespace rbc::io
