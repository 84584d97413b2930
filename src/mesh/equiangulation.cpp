#include "mesh/equiangulation.h"

#include <cmath>
#include <unordered_set>

namespace rbc::mesh {
namespace {

// Angle at p in the triangle (p, a, b).
double angle_at(std::span<const double> x, int p, int a, int b) {
  double u[3], v[3];
  for (int i = 0; i < 3; ++i) u[i] = x[3 * a + i] - x[3 * p + i], v[i] = x[3 * b + i] - x[3 * p + i];
  const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return std::atan2(std::hypot(c[0], c[1], c[2]), u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
}

long long key(int a, int b) {
  return a < b ? (static_cast<long long>(a) << 32) | b : (static_cast<long long>(b) << 32) | a;
}

}  // namespace

int equiangulate(int vertices, std::vector<Face>& faces, std::span<const double> x, int max_passes) {
  int flips = 0;
  for (int pass = 0; pass < max_passes; ++pass) {
    const TriMesh mesh(vertices, faces);
    std::unordered_set<long long> edges;
    std::vector<int> valence(vertices, 0);
    for (const Edge& e : mesh.edges()) edges.insert(key(e.v1, e.v2)), ++valence[e.v1], ++valence[e.v2];
    // A face flipped in this pass is not touched again until the edge table is rebuilt.
    std::vector<char> touched(faces.size(), 0);
    int made = 0;
    for (const Edge& e : mesh.edges()) {
      if (touched[e.fa] || touched[e.fb]) continue;
      if (angle_at(x, e.w3, e.v1, e.v2) + angle_at(x, e.w4, e.v1, e.v2) <= M_PI + 1e-12) continue;
      if (edges.count(key(e.w3, e.w4)) || valence[e.v1] <= 3 || valence[e.v2] <= 3) continue;
      // Face A = (v1, v2, w3) and B = (v2, v1, w4) bound the quad v1 → w4 → v2 → w3; its other
      // diagonal gives (v1, w4, w3) and (w4, v2, w3), oriented as before.
      faces[e.fa] = {e.v1, e.w4, e.w3};
      faces[e.fb] = {e.w4, e.v2, e.w3};
      edges.erase(key(e.v1, e.v2)), edges.insert(key(e.w3, e.w4));
      --valence[e.v1], --valence[e.v2], ++valence[e.w3], ++valence[e.w4];
      touched[e.fa] = touched[e.fb] = 1;
      ++made;
    }
    flips += made;
    if (made == 0) break;
  }
  return flips;
}

}  // namespace rbc::mesh
