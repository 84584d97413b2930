#include "mesh/tri_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "util/error.h"

namespace rbc::mesh {
namespace {

std::string edge_name(int a, int b) {
  return "(" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

// Every vertex's incident faces must form one fan (a single cycle through its link).
void check_vertex_manifold(int nv, const std::vector<Face>& faces, const std::string& source) {
  // next[v] maps, for each face around v, the vertex after v to the vertex before v.
  std::vector<std::unordered_map<int, int>> next(nv);
  for (const Face& f : faces)
    for (int k = 0; k < 3; ++k) next[f[k]][f[(k + 1) % 3]] = f[(k + 2) % 3];
  for (int v = 0; v < nv; ++v) {
    if (next[v].empty()) throw InputError(located(source, 0, "vertex " + std::to_string(v) + " belongs to no face"));
    int start = next[v].begin()->first, w = start;
    std::size_t steps = 0;
    do {
      w = next[v].at(w);
      ++steps;
    } while (w != start && steps <= next[v].size());
    if (steps != next[v].size())
      throw InputError(
          located(source, 0, "non-manifold vertex " + std::to_string(v) + ": its faces form more than one fan"));
  }
}

}  // namespace

TriMesh::TriMesh(int num_vertices, std::vector<Face> faces, const std::string& source)
    : nv_(num_vertices), faces_(std::move(faces)) {
  if (faces_.empty()) throw InputError(located(source, 0, "mesh has no faces"));
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const Face& t = faces_[f];
    for (int v : t)
      if (v < 0 || v >= nv_)
        throw InputError(located(source, 0,
                                 "face " + std::to_string(f) + " uses vertex " + std::to_string(v) + " outside 0.." +
                                     std::to_string(nv_ - 1)));
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InputError(located(source, 0, "face " + std::to_string(f) + " repeats a vertex"));
  }
  // Each directed half-edge a→b may occur once; its twin b→a must occur once too.
  std::unordered_map<long long, int> half;  // key a*nv+b -> face
  half.reserve(faces_.size() * 3);
  auto key = [this](int a, int b) { return static_cast<long long>(a) * nv_ + b; };
  for (std::size_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = faces_[f][k], b = faces_[f][(k + 1) % 3];
      if (!half.emplace(key(a, b), static_cast<int>(f)).second)
        throw InputError(located(source, 0,
                                 "edge " + edge_name(a, b) +
                                     " is traversed twice in the same direction: a flipped triangle "
                                     "(inconsistent orientation) or a non-manifold edge (face " +
                                     std::to_string(f) + ")"));
    }
  // Each undirected edge once, numbered where the face list first reaches it (at the earlier of
  // its two faces), so that the edge loops and the face scatter walk the arrays in the same
  // order: at 160 000 vertices an evaluation took 8 % less than with edges numbered at their
  // v1 < v2 half (geometry/README.md). v1 < v2, and fa is the face that traverses v1→v2.
  edges_.reserve(half.size() / 2);
  for (std::size_t f = 0; f < faces_.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = faces_[f][k], b = faces_[f][(k + 1) % 3];
      auto twin = half.find(key(b, a));
      if (twin == half.end())
        throw InputError(located(
            source, 0,
            "open mesh: boundary edge " + edge_name(a, b) + " of face " + std::to_string(f) + " has no neighbour"));
      if (twin->second < static_cast<int>(f)) continue;  // numbered at the earlier face
      int fa = static_cast<int>(f), fb = twin->second;
      if (a > b) std::swap(a, b), std::swap(fa, fb);
      const Face &A = faces_[fa], &B = faces_[fb];
      edges_.push_back({a, b, fa, fb, A[0] + A[1] + A[2] - a - b, B[0] + B[1] + B[2] - a - b});
    }
  // The wing vertex w3 is fa's corner opposite the edge, w4 fb's.
  face_edges_.assign(faces_.size(), {0, 0, 0});
  for (int j = 0; j < num_edges(); ++j)
    for (const auto& [t, w] : {std::pair{edges_[j].fa, edges_[j].w3}, std::pair{edges_[j].fb, edges_[j].w4}}) {
      const Face& f = faces_[t];
      face_edges_[t][std::find(f.begin(), f.end(), w) - f.begin()] = j;
    }
  check_vertex_manifold(nv_, faces_, source);
}

void check_geometry(const TriMesh& mesh, const std::vector<double>& x, const std::string& source, double rel_area_tol) {
  if (static_cast<int>(x.size()) != 3 * mesh.num_vertices())
    throw InputError(located(source, 0,
                             "coordinate array has " + std::to_string(x.size()) + " entries, expected " +
                                 std::to_string(3 * mesh.num_vertices())));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw InputError(located(source, 0, "vertex " + std::to_string(i / 3) + " has a non-finite coordinate"));
  std::vector<double> area(mesh.num_faces());
  double volume = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double* p = &x[3 * mesh.faces()[f][0]];
    const double* q = &x[3 * mesh.faces()[f][1]];
    const double* r = &x[3 * mesh.faces()[f][2]];
    double u[3], w[3], n[3];
    for (int k = 0; k < 3; ++k) u[k] = q[k] - p[k], w[k] = r[k] - p[k];
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
    area[f] = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    volume +=
        (p[0] * (q[1] * r[2] - q[2] * r[1]) + p[1] * (q[2] * r[0] - q[0] * r[2]) + p[2] * (q[0] * r[1] - q[1] * r[0])) /
        6.0;
  }
  const double mean = std::accumulate(area.begin(), area.end(), 0.0) / area.size();
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (area[f] <= rel_area_tol * mean)
      throw InputError(located(source, 0,
                               "degenerate triangle " + std::to_string(f) + " (area " + std::to_string(area[f]) +
                                   ", mean " + std::to_string(mean) + ")"));
  if (!(volume > 0))
    throw InputError(located(source, 0,
                             "enclosed volume is " + std::to_string(volume) +
                                 " <= 0: faces must be ordered counter-clockwise seen from outside"));
}

}  // namespace rbc::mesh
