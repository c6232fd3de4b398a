#pragma once
// Internal: the ConvexHull of a convex polytope given with its triangulated boundary
// (RigidModel::fromConvexPolytope), checked instead of computed.

#include <array>
#include <cstdint>
#include <vector>

#include <cdist/hull.hpp>

namespace cdist::detail {

/// The hull of the polytope with these vertices and boundary triangles (counter-clockwise
/// seen from outside): the vertices as given (source_index the identity), the triangles,
/// their unit normals and the adjacency along their edges. The input must describe a convex
/// polytope exactly (disp.hpp lists the checks); the vertices must be finite.
/// @throws Error InvalidArgument naming the first check that fails.
ConvexHull hullOfConvexPolytope(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<std::uint32_t, 3>>& facets);

}  // namespace cdist::detail
