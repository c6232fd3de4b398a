#pragma once
// Internal: the vertex adjacency of a ConvexHull (its compressed neighbour lists) from the
// hull's edges, shared by the Qhull path (hull.cpp) and the known-polytope path
// (convex_polytope.cpp).

#include <cstdint>
#include <utility>
#include <vector>

#include <cdist/hull.hpp>

namespace cdist::detail {

using Edge = std::pair<std::uint32_t, std::uint32_t>;  // (smaller, larger) vertex index

/// Fills hull.neighbor_offsets and hull.neighbors from a list of edges (duplicates allowed,
/// any order; the list is sorted and deduplicated in place).
void setAdjacency(ConvexHull& hull, std::vector<Edge>& edges);

}  // namespace cdist::detail
