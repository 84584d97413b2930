#pragma once
// Test meshes and models built in code (no files): perturbed stress-free spheroids.
#include "energy/model.h"
#include "mesh/shapes.h"

namespace rbc::test {

/// SFS of docs/model.md §2 at `level`, plus a perturbed copy (uniform noise of `noise` µm, fixed seed).
struct PerturbedSfs {
  mesh::Surface sfs;
  std::vector<double> x;
  PerturbedSfs(int level, double noise, std::uint64_t seed = 42) : sfs(mesh::stress_free_spheroid(level, 140, 0.94)) {
    x = sfs.x;
    mesh::perturb(x, noise, seed);
  }
};

inline energy::ModelParams all_terms(energy::TermForm form, int n = 2) {
  energy::ModelParams p;
  energy::set_form(p, form);
  p.n = n;
  return p;
}

/// Every term off but one, with the given law.
inline energy::ModelParams only(energy::Property prop, energy::LawKind law) {
  energy::ModelParams p;
  for (const auto& i : energy::properties()) p.set_law(i.property, energy::LawKind::Off);
  p.set_law(prop, law);
  return p;
}

}  // namespace rbc::test
