#include "energy/load_patches.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "util/error.h"

namespace rbc::energy {
namespace {

double along(std::span<const double> x, int v, const std::array<double, 3>& e) {
  return x[3 * v] * e[0] + x[3 * v + 1] * e[1] + x[3 * v + 2] * e[2];
}

// The vertices within radius of vertex c.
std::vector<int> ball(std::span<const double> x, int c, double radius) {
  std::vector<int> out;
  for (int v = 0; v < static_cast<int>(x.size() / 3); ++v) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (x[3 * v + k] - x[3 * c + k]) * (x[3 * v + k] - x[3 * c + k]);
    if (d2 <= radius * radius) out.push_back(v);
  }
  return out;
}

}  // namespace

ContactPatches contact_patches(std::span<const double> x, const std::array<double, 3>& axis, double fraction,
                               double diameter) {
  const int n = static_cast<int>(x.size() / 3);
  // Vertices in order along the axis; ties by index, so the choice never depends on the sort.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double pa = along(x, a, axis), pb = along(x, b, axis);
    return pa != pb ? pa > pb : a < b;
  });
  ContactPatches p;
  if (diameter > 0) {
    p.plus = ball(x, order.front(), diameter / 2);
    p.minus = ball(x, order.back(), diameter / 2);
  } else {
    const int k = static_cast<int>(std::lround(fraction * n));
    if (k < 1)
      throw InputError("load.patch_fraction: " + std::to_string(fraction) + " of " + std::to_string(n) +
                       " vertices selects none; raise it or give load.contact_diameter");
    p.plus.assign(order.begin(), order.begin() + std::min(k, n));
    p.minus.assign(order.end() - std::min(k, n), order.end());
  }
  std::sort(p.plus.begin(), p.plus.end());
  std::sort(p.minus.begin(), p.minus.end());
  std::vector<int> shared;
  std::set_intersection(p.plus.begin(), p.plus.end(), p.minus.begin(), p.minus.end(), std::back_inserter(shared));
  if (!shared.empty())
    throw InputError(std::string(diameter > 0 ? "load.contact_diameter" : "load.patch_fraction") +
                     ": the two contact patches overlap (" + std::to_string(shared.size()) +
                     " shared vertices); make them smaller");
  return p;
}

}  // namespace rbc::energy
