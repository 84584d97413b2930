#pragma once
// Items sorted into bins by a counting sort: the layout of the spatial grids (the contact term's
// cells, the shape measures' columns and cells). Bin c holds items[begin[c]] … items[begin[c + 1]
// − 1], in ascending item order.
#include <vector>

namespace rbc {

struct Bins {
  std::vector<int> begin, items;

  Bins() = default;
  /// Items 0 … n − 1 into `count` bins: bins_of(i, add) calls add(c) for each bin c that item i
  /// goes in. It is called twice per item, once to count and once to place.
  template <class BinsOf>
  Bins(long count, int n, const BinsOf& bins_of) : begin(count + 1, 0) {
    for (int i = 0; i < n; ++i) bins_of(i, [this](long c) { ++begin[c + 1]; });
    for (long c = 0; c < count; ++c) begin[c + 1] += begin[c];
    items.resize(begin[count]);
    std::vector<int> fill(begin.begin(), begin.end() - 1);
    for (int i = 0; i < n; ++i) bins_of(i, [&](long c) { items[fill[c]++] = i; });
  }
};

}  // namespace rbc
