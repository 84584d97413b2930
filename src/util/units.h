#pragma once
// Simulation units (l = 1 µm, ε = 4.142e-21 J, m = 1e-9 kg; docs/model.md §1) and the physical
// dimension of a configurable quantity, which says how SI input is converted and which unit the
// documentation names. Every layer that declares configurable values uses it; none converts.
#include <cmath>
#include <string>
#include <string_view>

namespace rbc::units {

inline constexpr double kEnergy = 4.142e-21, kLength = 1e-6, kMass = 1e-9;  // SI value of one ε, l, m
inline const double kTime = kLength * std::sqrt(kMass / kEnergy);           // τ = 0.491356 s

enum class Dim { None, Length, Area, Volume, Energy, Stiffness, Pressure, Force, Curvature, Time, Mass, Damping };

struct DimInfo {
  const char *sim, *si;
  double si_per_sim;  // value_SI = value_sim × si_per_sim
};

inline DimInfo dim_info(Dim d) {
  switch (d) {
    case Dim::None:
      return {"", "", 1};
    case Dim::Length:
      return {"µm", "m", kLength};
    case Dim::Area:
      return {"µm²", "m²", kLength * kLength};
    case Dim::Volume:
      return {"µm³", "m³", kLength * kLength * kLength};
    case Dim::Energy:
      return {"ε", "J", kEnergy};
    case Dim::Stiffness:
      return {"ε/µm²", "N/m", kEnergy / (kLength * kLength)};
    case Dim::Pressure:
      return {"ε/µm³", "J/m³", kEnergy / (kLength * kLength * kLength)};
    case Dim::Force:
      return {"ε/µm", "N", kEnergy / kLength};
    case Dim::Curvature:
      return {"1/µm", "1/m", 1 / kLength};
    case Dim::Time:
      return {"τ = 0.491356 s", "s", kTime};
    case Dim::Mass:
      return {"m = 1e-9 kg", "kg", kMass};
    case Dim::Damping:
      return {"m/τ", "kg/s", kMass / kTime};
  }
  return {"", "", 1};
}

/// A quantity written with its unit, "192.7 pN" or "600 eps/um^2", in simulation units. Accepted
/// units: the simulation unit (ASCII spellings eps, um, ^2, ^3 too), the SI unit, and for force,
/// stiffness, energy, pressure, length and time the SI unit with a prefix p n u µ m k.
/// False if the text is not a number followed by one of them.
bool parse_quantity(std::string_view text, Dim d, double& sim_value);
/// The accepted unit spellings of d, for error messages ("µm, um, m, pm, nm, …").
std::string accepted_units(Dim d);

}  // namespace rbc::units
