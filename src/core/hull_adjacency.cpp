#include "hull_adjacency.hpp"

#include <algorithm>

namespace cdist::detail {

void setAdjacency(ConvexHull& hull, std::vector<Edge>& edges) {
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const std::size_t n = hull.vertices.size();
  std::vector<std::uint32_t> degree(n, 0);
  for (const auto& e : edges) ++degree[e.first], ++degree[e.second];
  hull.neighbor_offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) hull.neighbor_offsets[i + 1] = hull.neighbor_offsets[i] + degree[i];
  hull.neighbors.assign(hull.neighbor_offsets[n], 0);
  std::vector<std::uint32_t> fill(hull.neighbor_offsets.begin(), hull.neighbor_offsets.end() - 1);
  for (const auto& e : edges) {
    hull.neighbors[fill[e.first]++] = e.second;
    hull.neighbors[fill[e.second]++] = e.first;
  }
}

}  // namespace cdist::detail
