#pragma once
// How a scatter over elements (each adding into a few vertices: backprop's faces into three) runs
// on several threads and still adds into every vertex in the serial order, so that a gradient is
// bit for bit the same for any number of threads.
//
// The elements are cut into contiguous chunks, one per thread. A chunk adds directly into the
// vertices that no earlier chunk touches; an element's contribution to a vertex that an earlier
// chunk touches is deferred, and the deferred ones are added after the chunks, chunk by chunk and
// each in element order. Every vertex then receives its contributions in element order, as in the
// serial loop. On the icosphere, whose elements come in a coherent order, few are deferred (about
// 1.5 % with two chunks at 40 962 vertices, when the edges had a pass of their own).
#include <vector>

namespace rbc::geometry {

class ScatterPlan {
 public:
  ScatterPlan() = default;
  /// `count` elements of `arity` ≤ 8 vertex slots each, vertex(e, s) the vertex in slot s of
  /// element e, cut into `chunks` contiguous ranges.
  template <class Vertex>
  ScatterPlan(int num_vertices, int count, int arity, int chunks, const Vertex& vertex);

  int chunks() const { return static_cast<int>(bounds_.size()) - 1; }
  int begin(int chunk) const { return bounds_[chunk]; }
  int end(int chunk) const { return bounds_[chunk + 1]; }
  /// Whether element e's contribution to the vertex in slot s waits for the earlier chunks.
  bool deferred(int e, int slot) const { return (deferred_[e] >> slot) & 1; }

 private:
  std::vector<int> bounds_{0};
  std::vector<unsigned char> deferred_;  // per element, a bit per slot
};

template <class Vertex>
ScatterPlan::ScatterPlan(int num_vertices, int count, int arity, int chunks, const Vertex& vertex)
    : bounds_(chunks + 1), deferred_(count, 0) {
  for (int c = 0; c <= chunks; ++c) bounds_[c] = static_cast<int>(static_cast<long long>(count) * c / chunks);
  std::vector<int> first(num_vertices, chunks);  // the earliest chunk that touches each vertex
  for (int c = chunks - 1; c >= 0; --c)
    for (int e = bounds_[c]; e < bounds_[c + 1]; ++e)
      for (int s = 0; s < arity; ++s) first[vertex(e, s)] = c;
  for (int c = 0; c < chunks; ++c)
    for (int e = bounds_[c]; e < bounds_[c + 1]; ++e)
      for (int s = 0; s < arity; ++s)
        if (first[vertex(e, s)] < c) deferred_[e] |= static_cast<unsigned char>(1u << s);
}

}  // namespace rbc::geometry
