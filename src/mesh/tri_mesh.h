#pragma once
// Connectivity of a closed, oriented triangle mesh, built once and never changed during a solve.
// Coordinates live outside, as a flat array x of 3·#V doubles (x0, y0, z0, x1, …), the layout
// NLopt, Ipopt and the integrator all share.
#include <array>
#include <string>
#include <vector>

namespace rbc::mesh {

using Face = std::array<int, 3>;

/// Edge (spring, hinge) j with end vertices v1 < v2; face A = (v1, v2, w3) traverses v1→v2 and
/// face B = (v2, v1, w4) traverses v2→v1, both outward (docs/model.md §3). The edges are numbered
/// in the order the face list first reaches them: min(fa, fb) never decreases with j.
struct Edge {
  int v1, v2;  // end vertices
  int fa, fb;  // the two faces
  int w3, w4;  // wing vertices: opposite v1v2 in fa and in fb
};

class TriMesh {
 public:
  /// Builds the edge/hinge table. Throws InputError (naming `source`) if the mesh is not a closed,
  /// consistently oriented, edge- and vertex-manifold triangle mesh with valid indices.
  TriMesh(int num_vertices, std::vector<Face> faces, const std::string& source = "mesh");

  int num_vertices() const { return nv_; }
  int num_faces() const { return static_cast<int>(faces_.size()); }
  int num_edges() const { return static_cast<int>(edges_.size()); }
  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<Edge>& edges() const { return edges_; }
  /// The three edges of each face, the one opposite corner k at k (Geometry::backprop adds each
  /// edge's gradients through its faces' corners).
  const std::vector<std::array<int, 3>>& face_edges() const { return face_edges_; }
  /// Euler characteristic V − E + F (2 for a sphere).
  int euler_characteristic() const { return nv_ - num_edges() + num_faces(); }

 private:
  int nv_;
  std::vector<Face> faces_;
  std::vector<Edge> edges_;
  std::vector<std::array<int, 3>> face_edges_;
};

/// Geometric validity of coordinates on a mesh: finite coordinates, no degenerate triangle
/// (area below rel_area_tol × mean area), positive enclosed volume (outward orientation).
/// Throws InputError naming `source` and the offending vertex or face.
void check_geometry(const TriMesh& mesh, const std::vector<double>& x, const std::string& source,
                    double rel_area_tol = 1e-8);

}  // namespace rbc::mesh
