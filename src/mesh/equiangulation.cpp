#include "mesh/equiangulation.h"

#include <cmath>
#include <unordered_set>

#include "mesh/mesh_quality.h"

namespace rbc::mesh {
namespace {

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
      if (corner_angle(x, e.w3, e.v1, e.v2) + corner_angle(x, e.w4, e.v1, e.v2) <= M_PI + 1e-12) continue;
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
