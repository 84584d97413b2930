#include "util/units.h"

#include <charconv>
#include <utility>
#include <vector>

namespace rbc::units {
namespace {

// Every spelling of d's units with its SI value: the simulation unit (and its ASCII form), the
// SI unit, and where a prefix scales the SI unit linearly, the prefixed SI units.
std::vector<std::pair<std::string, double>> spellings(Dim d) {
  const DimInfo i = dim_info(d);
  std::vector<std::pair<std::string, double>> out;
  if (d == Dim::None) return out;
  std::string ascii = i.sim;
  for (auto [from, to] : {std::pair<std::string, std::string>{"ε", "eps"}, {"µ", "u"}, {"²", "^2"}, {"³", "^3"}})
    for (std::size_t at; (at = ascii.find(from)) != std::string::npos;) ascii.replace(at, from.size(), to);
  if (d != Dim::Time && d != Dim::Mass && d != Dim::Damping) {
    out.emplace_back(i.sim, i.si_per_sim);
    if (ascii != i.sim) out.emplace_back(ascii, i.si_per_sim);
  }
  out.emplace_back(i.si, 1.0);
  const bool prefixable = d == Dim::Force || d == Dim::Stiffness || d == Dim::Energy || d == Dim::Pressure ||
                          d == Dim::Length || d == Dim::Time;
  if (prefixable)
    for (auto [p, f] :
         {std::pair<const char*, double>{"p", 1e-12}, {"n", 1e-9}, {"u", 1e-6}, {"µ", 1e-6}, {"m", 1e-3}, {"k", 1e3}})
      out.emplace_back(std::string(p) + i.si, f);
  return out;
}

}  // namespace

bool parse_quantity(std::string_view text, Dim d, double& sim_value) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || !std::isfinite(v)) return false;
  std::string_view unit(r.ptr, text.data() + text.size() - r.ptr);
  while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
  while (!unit.empty() && unit.back() == ' ') unit.remove_suffix(1);
  for (const auto& [name, si] : spellings(d))
    if (unit == name) {
      sim_value = v * si / dim_info(d).si_per_sim;
      return true;
    }
  return false;
}

std::string accepted_units(Dim d) {
  std::string out;
  for (const auto& [name, si] : spellings(d)) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace rbc::units
