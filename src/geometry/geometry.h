#pragma once
// Per-evaluation geometry of a mesh at coordinates x, and the one chain-rule pass that turns
// derivatives with respect to the primitive quantities into vertex gradients.
//
// Every energy term of the model is a function of four primitive quantities only: edge lengths
// l_j, dihedral angles θ_j, face areas a_t and the enclosed volume V (docs/model.md §3). So a term never
// differentiates geometry itself: it adds ∂U/∂l_j, ∂U/∂θ_j, ∂U/∂a_t, ∂U/∂V into an Adjoint, and
// Geometry::backprop applies ∂l/∂x, ∂θ/∂x, ∂a/∂x, ∂V/∂x once for all terms (docs/model.md §6).
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "geometry/scatter_plan.h"
#include "mesh/tri_mesh.h"

namespace rbc::geometry {

/// Which primitive quantities an evaluation needs (bitmask; absent terms add nothing).
// kCoordinates: the term depends on vertex positions directly (an external load), through Adjoint::dx.
enum Needs : unsigned { kLengths = 1, kAreas = 2, kAngles = 4, kVolume = 8, kCoordinates = 16 };

/// ∂U/∂(primitive): one entry per edge (l, θ), per face (a), and the volume.
struct Adjoint {
  // ds: per edge, the adjoint of the edge's two faces together (c·(∇a_A + ∇a_B)), so that a
  // per-edge term writes only its own entries and the edge loop can run in parallel.
  std::vector<double> dl, dtheta, da, ds;
  double dV = 0;
  // ∂U/∂x of terms that depend on the coordinates themselves (3·#V); empty when none does, so
  // that a model without such a term never touches it.
  std::vector<double> dx;
  void reset(const mesh::TriMesh& m, unsigned needs = 0);
};

class Geometry {
 public:
  explicit Geometry(const mesh::TriMesh& mesh);

  /// Recomputes the quantities in `needs` (angles imply areas and lengths) at x (3·#V doubles).
  void update(std::span<const double> x, unsigned needs);

  const mesh::TriMesh& mesh() const { return mesh_; }
  /// Whether loops over this mesh's elements run on several threads (util/parallel.h).
  bool parallel() const { return parallel_; }
  /// The coordinates of the last update (a copy: the geometry never refers to a caller's array).
  std::span<const double> x() const { return x_; }
  /// Whether the quantities in `needs` are current at x.
  bool current_at(std::span<const double> x, unsigned needs) const;
  double length(int j) const { return len_[j]; }
  double angle(int j) const { return theta_[j]; }
  double area(int t) const { return area_[t]; }
  /// Edge area a_j^s = (a_A + a_B)/3 (docs/model.md §3; Σ_j a_j^s = A).
  double edge_area(int j) const { return (area_[wing_faces_[j][0]] + area_[wing_faces_[j][1]]) / 3.0; }
  /// 1/a_j^s (needs kAngles: the angle pass, which the bending terms need anyway, takes it).
  double inverse_edge_area(int j) const { return inv_edge_area_[j]; }
  double total_area() const;
  /// l̄ = Σ l_j / #E (needs kLengths).
  double mean_length() const;
  double volume() const { return volume_; }
  /// ΔA = D0 Σ l θ (DDAD) and ΔA′ = D0 Σ l |θ|_ϵ (DIAD, |θ|_ϵ = √(θ²+ϵ²) − ϵ; ϵ = 0: |θ|).
  double delta_a(double D0) const;
  double delta_a_prime(double D0, double eps) const;
  /// ΔA and ΔA′ as above, Σ_j m_j (m_j = θ_j l_j / a_j^s) and Σ_j l_j in one pass, each sum in the
  /// order of its own pass: what a history row takes at every iteration (solver/monitor.cpp),
  /// where the four passes cost 0.1 s of a level-6 solve.
  struct EdgeSums {
    double delta_a, delta_a_prime, curvature, length;
  };
  EdgeSums edge_sums(double D0, double eps) const;

  /// grad += Σ adj · ∂(primitive)/∂x. Requires the quantities the adjoint touches to be current.
  /// Runs on several threads when the geometry does (scatter_plan.h), bit for bit the serial sum.
  /// Not to be called on one Geometry from two threads at once (it keeps its scratch).
  void backprop(const Adjoint& adj, std::span<double> grad) const;

  /// Per-element gradients (docs/model.md §6), the kernels of backprop and of the Gauss–Newton blocks:
  /// ∂l_j/∂(x_v1, x_v2) [6]; ∂a_t/∂(x_p, x_q, x_r) [9]; ∂θ_j/∂(x_v1, x_v2, x_w3, x_w4) [12].
  void length_gradient(int j, double out[6]) const;
  void area_gradient(int t, double out[9]) const;
  void angle_gradient(int j, double out[12]) const;

 private:
  const mesh::TriMesh& mesh_;
  bool parallel_;
  // Each edge's ends (v1, v2) and faces (fa, fb) apart from the rest of mesh::Edge: the passes
  // that need only one pair then read a third of the bytes (at level 7 the edge table is 12 MB).
  std::vector<std::array<int, 2>> ends_, wing_faces_;
  std::vector<double> x_;
  unsigned computed_ = 0;
  // The reciprocals 1/l and 1/(2a) are kept from the update, which divides once per element
  // anyway: backprop then multiplies (a division costs the core as much as a dozen products).
  // ê is not kept: at level 7 writing it and reading it back cost more than forming it again,
  // (x_v2 − x_v1)·(1/l), in the angle pass and the gradient kernels (the same bits either way).
  std::vector<double> len_, inv_len_;          // per edge: l, 1/l
  void unit_edge(int j, double e[3]) const;    // ê of edge j, from x and 1/l
  std::vector<double> area_, inv_twice_area_;  // per face: a, 1/(2a)
  // Per face its unit normal and, again, its area, in one 32-byte record: the angle pass reads
  // both for each wing of a hinge, and so finds them in one cache line (level 7 0.95–0.99 of the time).
  struct alignas(32) NormalArea {
    double n[3], a;
  };
  std::vector<NormalArea> normal_area_;
  std::vector<double> theta_, inv_edge_area_;  // per edge: θ, 1/a^s
  double volume_ = 0;

  // backprop's one element loop, handing every vertex its contribution through add(face, slot,
  // vertex, value[3]): straight into the gradient, or deferred by a parallel chunk.
  template <class Add>
  void scatter_faces(const Adjoint& adj, int begin, int end, const Add& add) const;
  void backprop_parallel(const Adjoint& adj, std::span<double> g, int threads) const;
  // The parallel backprop's chunks, made for the thread count of its first call (and again if
  // that changes), and each chunk's deferred contributions.
  struct Deferred {
    int vertex;
    double value[3];
  };
  mutable ScatterPlan face_plan_;
  mutable std::vector<std::vector<Deferred>> deferred_;
};

/// ∂θ/∂(x_v1, x_v2, x_w3, x_w4) of one hinge from its unit edge e (v1 → v2), 1/l, wings
/// r3 = x_w3 − x_v1, r4 = x_w4 − x_v1, its faces' unit normals (fa holds w3) and inverse wing
/// heights 1/h = l/(2a): the kernel of Geometry::angle_gradient, also for points that are not a
/// Geometry's (hessians.cpp).
void hinge_gradient(const double* e, double inv_l, const double* r3, const double* r4, const double* na, double inv_ha,
                    const double* nb, double inv_hb, double out[12]);

/// |θ| below which a hinge counts as at the corner of the exact |θ| (rad).
inline constexpr double kCornerAngle = 1e-5;

/// Hinges at the corner of the exact |θ| (|θ| < kCornerAngle): where the DIAD term has no gradient
/// and a smooth minimiser stalls (docs/model.md §6). Needs angles.
inline int flat_hinges(const Geometry& g) {
  int n = 0;
  for (int j = 0; j < g.mesh().num_edges(); ++j) n += std::abs(g.angle(j)) < kCornerAngle;
  return n;
}

/// |θ|_ϵ and its derivative (the optional DIAD smoothing of docs/model.md §6; ϵ = 0 is the exact |θ|).
inline double smooth_abs(double t, double eps) {
  return eps > 0 ? std::sqrt(t * t + eps * eps) - eps : std::abs(t);
}
// The exact sign as (t > 0) − (t < 0), without a branch: a discocyte's hinges change sign often
// along the edge order, and the branch it replaced mispredicted on a quarter of ΔA′'s pass at level 7.
inline double smooth_sign(double t, double eps) {
  return eps > 0 ? t / std::sqrt(t * t + eps * eps) : static_cast<double>((t > 0) - (t < 0));
}

}  // namespace rbc::geometry
