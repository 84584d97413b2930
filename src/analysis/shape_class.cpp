#include "analysis/shape_class.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "analysis/shape_measures.h"
#include "geometry/geometry.h"

namespace rbc::analysis {

using geometry::Geometry;
using geometry::reduced_volume;

namespace {

using Eigen::Vector3d;

struct Region {
  std::vector<int> vertices;
  double area = 0;
  Vector3d normal = Vector3d::Zero();  // area-weighted sum of vertex normals
  double peak = 0;                     // most extreme h
};

using Adjacency = std::vector<std::vector<int>>;

Adjacency adjacency(const mesh::TriMesh& m) {
  Adjacency adj(m.num_vertices());
  for (const mesh::Edge& e : m.edges()) adj[e.v1].push_back(e.v2), adj[e.v2].push_back(e.v1);
  return adj;
}

// Connected components (through mesh edges) of the vertices where `in` holds.
std::vector<Region> regions(const Adjacency& adj, const std::vector<char>& in) {
  const int nv = static_cast<int>(adj.size());
  std::vector<int> label(nv, -1);
  std::vector<Region> out;
  for (int s = 0; s < nv; ++s) {
    if (!in[s] || label[s] >= 0) continue;
    Region r;
    std::vector<int> stack{s};
    label[s] = static_cast<int>(out.size());
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      r.vertices.push_back(v);
      for (int w : adj[v])
        if (in[w] && label[w] < 0) label[w] = label[s], stack.push_back(w);
    }
    out.push_back(std::move(r));
  }
  return out;
}

// Height and base width of the spicules ([T]'s Figs. 8–9), medians in µm. A spicule's foot is where
// the curvature falls back to the body's: its base is the boundary ring of the connected region of
// h above the median h that holds its tip region. Height: from the base ring's mean level to the
// tip, along the tip region's mean normal; base width: twice the ring's mean distance from that
// axis. A spicule whose region above the median holds another one (joined feet) is not measured.
template <class Position>
void spicule_size(const Adjacency& adj, const std::vector<double>& h, const Position& p,
                  const std::vector<Region>& spicules, ShapeClass& c) {
  const int nv = static_cast<int>(h.size());
  std::vector<double> sorted = h;
  std::nth_element(sorted.begin(), sorted.begin() + nv / 2, sorted.end());
  const double body = sorted[nv / 2];
  std::vector<char> raised(nv);
  for (int v = 0; v < nv; ++v) raised[v] = h[v] > body;
  const std::vector<Region> feet = regions(adj, raised);
  std::vector<int> foot_of(nv, -1), on_foot(feet.size(), 0);
  for (std::size_t k = 0; k < feet.size(); ++k)
    for (int v : feet[k].vertices) foot_of[v] = static_cast<int>(k);
  for (const Region& s : spicules) ++on_foot[foot_of[s.vertices[0]]];
  std::vector<double> heights, widths;
  for (const Region& s : spicules) {
    const int k = foot_of[s.vertices[0]];
    if (on_foot[k] != 1) continue;
    const Vector3d axis = s.normal.normalized();
    Vector3d tip = p(s.vertices[0]);
    for (int v : s.vertices)
      if (p(v).dot(axis) > tip.dot(axis)) tip = p(v);
    double depth = 0, radius = 0;
    int ring = 0;
    for (int v : feet[k].vertices) {
      bool edge = false;
      for (int w : adj[v]) edge |= !raised[w];
      if (!edge) continue;
      const Vector3d d = p(v) - tip;
      depth += d.dot(axis), radius += (d - d.dot(axis) * axis).norm(), ++ring;
    }
    if (ring == 0) continue;
    heights.push_back(-depth / ring), widths.push_back(2 * radius / ring);
  }
  auto median = [](std::vector<double>& v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  c.spicules_measured = static_cast<int>(heights.size());
  c.spicule_height = median(heights), c.spicule_base_width = median(widths);
}

}  // namespace

ShapeClass classify_shape(const mesh::TriMesh& m, std::span<const double> x) {
  Geometry g(m);
  g.update(x, geometry::kAngles | geometry::kVolume);
  const int nv = m.num_vertices();
  const double A = g.total_area(), R = std::sqrt(A / (4 * M_PI));
  ShapeClass c;
  c.asphericity = asphericity(x);
  c.reduced_volume = reduced_volume(A, g.volume());

  // Vertex areas, normals and mean curvature H_v = Σ_e l_e θ_e / (4 A_v) (∫H dA = ½ Σ l θ).
  std::vector<double> av(nv, 0.0), h(nv, 0.0);
  std::vector<Vector3d> normal(nv, Vector3d::Zero());
  auto p = [&](int v) { return Vector3d(x[3 * v], x[3 * v + 1], x[3 * v + 2]); };
  for (int t = 0; t < m.num_faces(); ++t) {
    const auto& f = m.faces()[t];
    const Vector3d n = (p(f[1]) - p(f[0])).cross(p(f[2]) - p(f[0]));  // 2·area·unit normal
    for (int v : f) av[v] += g.area(t) / 3, normal[v] += n;
  }
  for (int j = 0; j < m.num_edges(); ++j) {
    const double w = g.length(j) * g.angle(j) / 4;
    h[m.edges()[j].v1] += w, h[m.edges()[j].v2] += w;
  }
  for (int v = 0; v < nv; ++v) h[v] *= R / av[v], normal[v].normalize();
  c.h_max = *std::max_element(h.begin(), h.end());
  c.h_min = *std::min_element(h.begin(), h.end());
  // The area-weighted average over each vertex's closed 1-ring.
  auto ring_average = [&](const std::vector<double>& f) {
    std::vector<double> sum(nv), weight(nv);
    for (int v = 0; v < nv; ++v) sum[v] = av[v] * f[v], weight[v] = av[v];
    for (const mesh::Edge& e : m.edges()) {
      sum[e.v1] += av[e.v2] * f[e.v2], weight[e.v1] += av[e.v2];
      sum[e.v2] += av[e.v1] * f[e.v1], weight[e.v2] += av[e.v1];
    }
    for (int v = 0; v < nv; ++v) sum[v] /= weight[v];
    return sum;
  };
  // Roughness is the part of h that varies from vertex to vertex: r = h − ⟨h⟩ is the 1-ring
  // residual, and r − ⟨r⟩ the part of it that a vertex's own neighbours do not share. A feature w
  // edges wide leaves ~h (l/w)⁴ of it, so a spicule resolved over a few edges fades as the mesh is
  // refined; vertex-scale crumpling passes at full amplitude at every resolution. The median, so
  // that the few vertices of sharp spicule tips do not count. (h minus its twice-averaged value
  // would leave ~h (l/w)² and read smooth level-4 spicules as nearly crumpled.)
  {
    std::vector<double> residual = h;
    const std::vector<double> mean = ring_average(h);
    for (int v = 0; v < nv; ++v) residual[v] -= mean[v];
    const std::vector<double> shared = ring_average(residual);
    for (int v = 0; v < nv; ++v) residual[v] = std::abs(residual[v] - shared[v]);
    std::nth_element(residual.begin(), residual.begin() + nv / 2, residual.end());
    c.roughness = residual[nv / 2];
  }
  // Regions are found on h averaged over 1-rings (twice): a spicule or dimple spans several
  // edges and survives; crumpling averages out and shows as roughness instead.
  for (int pass = 0; pass < kSmoothing; ++pass) h = ring_average(h);
  auto fill = [&](Region& r, bool highest) {
    for (int v : r.vertices) {
      r.area += av[v];
      r.normal += av[v] * normal[v];
      r.peak = highest ? std::max(r.peak, h[v]) : std::min(r.peak, h[v]);
    }
  };

  const Adjacency adj = adjacency(m);

  // Spicules: separated, small regions of high positive curvature with a sharp tip.
  std::vector<char> high(nv);
  for (int v = 0; v < nv; ++v) high[v] = h[v] > kSpiculeRegion;
  std::vector<Region> spicules;
  for (Region& r : regions(adj, high)) {
    fill(r, true);
    // Compact too: a sharp rim is a ring of high curvature, not a spicule.
    Vector3d mid = Vector3d::Zero();
    for (int v : r.vertices) mid += av[v] * p(v);
    mid /= r.area;
    double extent = 0;
    for (int v : r.vertices) extent = std::max(extent, (p(v) - mid).norm());
    if (r.peak > kSpiculePeak && r.area <= kSpiculeMaxArea * A && extent <= kSpiculeMaxExtent * R)
      spicules.push_back(std::move(r));
  }
  c.spicules = static_cast<int>(spicules.size());
  spicule_size(adj, h, p, spicules, c);

  // Concave regions (dimples, cup interiors, invaginations), largest first.
  std::vector<char> low(nv);
  for (int v = 0; v < nv; ++v) low[v] = h[v] < kConcave;
  std::vector<Region> concave;
  for (Region& r : regions(adj, low)) {
    fill(r, false);
    if (r.area >= kConcaveArea * A) concave.push_back(std::move(r));
  }
  std::sort(concave.begin(), concave.end(), [](const Region& a, const Region& b) { return a.area > b.area; });
  c.concave_regions = static_cast<int>(concave.size());
  c.opposite_dimples = concave.size() >= 2 && concave[0].normal.normalized().dot(concave[1].normal.normalized()) < -0.3;

  Vector3d centre = Vector3d::Zero();
  for (int v = 0; v < nv; ++v) centre += av[v] * p(v);
  centre /= A;

  // Outline crenation, in the plane normal to the shortest principal axis.
  {
    Eigen::Matrix3d gyr = Eigen::Matrix3d::Zero();
    for (int v = 0; v < nv; ++v) gyr += (p(v) - centre) * (p(v) - centre).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(gyr);
    const Vector3d e1 = es.eigenvectors().col(2), e2 = es.eigenvectors().col(1);
    constexpr int kSectors = 24;
    std::vector<double> outline(kSectors, 0.0);
    for (int v = 0; v < nv; ++v) {
      const Vector3d d = p(v) - centre;
      const double a = std::atan2(d.dot(e2), d.dot(e1));
      const int s = std::min(kSectors - 1, static_cast<int>((a + M_PI) / (2 * M_PI) * kSectors));
      outline[s] = std::max(outline[s], std::hypot(d.dot(e1), d.dot(e2)));
    }
    // Crenation is scalloping, the outline's harmonics of order 3 and up: its mean, an off-centre
    // shift (order 1) and an oval (order 2) are taken out first, so that an oval cup or disc does
    // not read as crenated (a stomatocyte elongated to 1.3:1 did, at 0.12).
    const double mean = std::accumulate(outline.begin(), outline.end(), 0.0) / kSectors;
    std::vector<double> scallops = outline;
    auto azimuth = [](int s) { return 2 * M_PI * (s + 0.5) / kSectors - M_PI; };  // sector s's centre
    for (int order = 1; order <= 2; ++order) {
      double a = 0, b = 0;
      for (int s = 0; s < kSectors; ++s) {
        a += 2 * outline[s] * std::cos(order * azimuth(s)) / kSectors;
        b += 2 * outline[s] * std::sin(order * azimuth(s)) / kSectors;
      }
      for (int s = 0; s < kSectors; ++s)
        scallops[s] -= a * std::cos(order * azimuth(s)) + b * std::sin(order * azimuth(s));
    }
    const auto [lo, hi] = std::minmax_element(scallops.begin(), scallops.end());
    c.crenation = mean > 0 ? (*hi - *lo) / mean : 0;
  }

  // The cup: its axis is the mean normal of the largest concave region (out of the mouth).
  if (!concave.empty() && !c.opposite_dimples) {
    const Vector3d axis = concave[0].normal.normalized();
    double s_min = INFINITY, s_max = -INFINITY, s_deep = INFINITY, rho_all = 0, rho_cup = 0;
    for (int v = 0; v < nv; ++v) {
      const Vector3d d = p(v) - centre;
      const double s = d.dot(axis);
      s_min = std::min(s_min, s), s_max = std::max(s_max, s);
      rho_all = std::max(rho_all, (d - s * axis).norm());
    }
    for (int v : concave[0].vertices) {
      const Vector3d d = p(v) - centre;
      s_deep = std::min(s_deep, d.dot(axis));
      rho_cup = std::max(rho_cup, (d - d.dot(axis) * axis).norm());
    }
    c.cup_depth = (s_max - s_deep) / (s_max - s_min);
    c.cup_opening = rho_cup / rho_all;
  }

  // The verdict, in order of precedence: spicules, two dimples, one cup, none.
  const bool flat = c.asphericity >= 0.05;
  if (c.roughness > kRough) {
    c.family = "other", c.subclass = "crumpled";  // mesh-scale, not a cell shape: refine or smooth
  } else if (concave.empty() && c.asphericity >= kPlate && c.crenation >= kPlateCorners && c.spicules <= 6) {
    c.family = "other", c.subclass = "polygonal plate";  // a flat polygon with a few sharp corners
  } else if (c.spicules >= 6 || (c.spicules >= 3 && c.asphericity < 0.10)) {
    c.family = "echinocyte";
    c.subclass = c.asphericity < 0.04 ? "E IV" : c.asphericity < 0.10 ? "E III" : "E II";
  } else if (flat && (c.spicules >= 1 || c.crenation >= kCrenated)) {
    c.family = "echinocyte", c.subclass = "E I";  // a disc whose outline is crenated
  } else if (c.opposite_dimples) {
    // Dimples are gently curved; creases (h far below −1) mean invaginations folded inward.
    if (flat && c.h_min > kCrease)
      c.family = "discocyte", c.subclass = "D";
    else
      c.family = "other", c.subclass = "double invagination";
  } else if (!concave.empty()) {
    c.family = "stomatocyte";
    // Shallow cup, deep bowl, deep invagination in a thickened body, nearly round cell.
    c.subclass = c.asphericity < kRoundCup                             ? "S IV"
                 : c.cup_depth < kShallowCup                           ? "S I"
                 : c.cup_depth < kDeepCup && c.asphericity >= kFlatCup ? "S II"
                                                                       : "S III";
  } else if (c.asphericity < 0.02) {
    c.family = "spherocyte", c.subclass = "sphere";
  } else {
    c.family = "other", c.subclass = "convex";
  }
  return c;
}

std::string describe(const ShapeClass& c) {
  return c.family + " (" + c.subclass + ")";
}

}  // namespace rbc::analysis
