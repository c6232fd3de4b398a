// Closed convex meshes (convex_surface.hpp).
#include "convex_surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace cdist::ccd::detail {

namespace {
constexpr double kRelativeTolerance = 1e-9;
}

bool coversHullBoundary(const Mesh& mesh, const ConvexHull& hull) {
  if (hull.dimension != 3 || mesh.triangles.empty() || hull.facets.size() != hull.facet_normals.size()) return false;
  const std::size_t nv = mesh.vertices.size();
  // 1. Every used vertex is a hull vertex: map mesh vertex → hull vertex.
  std::vector<std::int64_t> to_hull(nv, -1);
  for (std::size_t h = 0; h < hull.source_index.size(); ++h)
    if (hull.source_index[h] < nv) to_hull[hull.source_index[h]] = static_cast<std::int64_t>(h);
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t)
      if (to_hull[i] < 0) return false;
  // Size of the hull, for the tolerances.
  double size = 0;
  for (const Vec3& p : hull.vertices) size = std::max(size, (p - hull.vertices[0]).norm());
  if (!(size > 0)) return false;
  const double plane_tol = kRelativeTolerance * size;
  // 2. Closed and oriented: each directed edge once, and its reverse once.
  std::unordered_map<std::uint64_t, int> edges;
  edges.reserve(3 * mesh.triangles.size());
  auto key = [](std::uint32_t i, std::uint32_t j) { return (std::uint64_t(i) << 32) | j; };
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = t[k], j = t[(k + 1) % 3];
      if (i == j) return false;
      if (++edges[key(i, j)] > 1) return false;
    }
  for (const auto& entry : edges) {
    const std::uint64_t e = entry.first;
    if (edges.find((e << 32) | (e >> 32)) == edges.end()) return false;  // (j, i) of (i, j)
  }
  // Hull facets around each hull vertex.
  std::vector<std::vector<std::uint32_t>> facets_at(hull.vertices.size());
  for (std::size_t f = 0; f < hull.facets.size(); ++f)
    for (std::uint32_t v : hull.facets[f]) facets_at[v].push_back(static_cast<std::uint32_t>(f));
  // 3. Each triangle in a facet plane, facing outwards; 4. total area.
  double mesh_area = 0;
  int side = 0;  // +1: every triangle faces outwards, −1: every one inwards (either is a cover)
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    mesh_area += 0.5 * n.norm();
    bool found = false;
    for (std::uint32_t f : facets_at[static_cast<std::size_t>(to_hull[t[0]])]) {
      const Vec3& u = hull.facet_normals[f];
      const Vec3& p = hull.vertices[hull.facets[f][0]];
      if (std::abs(u.dot(a - p)) <= plane_tol && std::abs(u.dot(b - p)) <= plane_tol &&
          std::abs(u.dot(c - p)) <= plane_tol) {
        const double facing = u.dot(n);
        if (facing == 0) found = true;  // a zero-area triangle covers nothing and no orientation
        else if (side == 0 || (facing > 0) == (side > 0)) side = facing > 0 ? 1 : -1, found = true;
        break;
      }
    }
    if (!found) return false;
  }
  double hull_area = 0;
  for (const auto& f : hull.facets)
    hull_area += 0.5 * (hull.vertices[f[1]] - hull.vertices[f[0]]).cross(hull.vertices[f[2]] - hull.vertices[f[0]]).norm();
  return std::abs(mesh_area - hull_area) <= kRelativeTolerance * hull_area;
}

}  // namespace cdist::ccd::detail
