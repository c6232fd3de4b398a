// Closed convex meshes (convex_surface.hpp).
#include "convex_surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace cdist::ccd::detail {

namespace {

constexpr double kRelativeTolerance = 1e-9;
// Finding the facets of a vertex that is not a hull vertex scans every facet; past this many
// (vertex, facet) tests the mesh is called general (correct, only slower) rather than wait.
constexpr std::size_t kFacetScanBudget = std::size_t(1) << 25;

// Index of the first vertex with exactly the same coordinates, for every vertex: welds the
// copies a triangle soup (STL, or an exporter's per-face vertices) gives every corner.
std::vector<std::uint32_t> weldExactDuplicates(const std::vector<Vec3>& vertices) {
  struct Hash {
    std::size_t operator()(const Vec3& p) const {
      std::size_t h = 0;
      for (int k = 0; k < 3; ++k) {
        const double c = p[k] == 0.0 ? 0.0 : p[k];  // −0 and +0 are the same point
        std::uint64_t bits;
        std::memcpy(&bits, &c, sizeof bits);
        h = h * 0x9E3779B97F4A7C15ull + (bits ^ (bits >> 29));
      }
      return h;
    }
  };
  struct Equal {
    bool operator()(const Vec3& p, const Vec3& q) const { return p[0] == q[0] && p[1] == q[1] && p[2] == q[2]; }
  };
  std::unordered_map<Vec3, std::uint32_t, Hash, Equal> first;
  first.reserve(vertices.size());
  std::vector<std::uint32_t> weld(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    weld[i] = first.emplace(vertices[i], static_cast<std::uint32_t>(i)).first->second;
  return weld;
}

}  // namespace

bool coversHullBoundary(const Mesh& mesh, const ConvexHull& hull, double* deviation) {
  if (deviation) *deviation = 0.0;
  if (hull.dimension != 3 || mesh.triangles.empty() || hull.facets.size() != hull.facet_normals.size()) return false;
  const std::size_t nv = mesh.vertices.size();
  double size = 0;  // of the hull, for the tolerances
  for (const Vec3& p : hull.vertices) size = std::max(size, (p - hull.vertices[0]).norm());
  if (!(size > 0)) return false;
  const double plane_tol = kRelativeTolerance * size;
  auto offPlane = [&](std::size_t f, const Vec3& x) {
    return std::abs(hull.facet_normals[f].dot(x - hull.vertices[hull.facets[f][0]]));
  };
  auto inPlane = [&](std::size_t f, const Vec3& x) { return offPlane(f, x) <= plane_tol; };

  // 1. Copies of a point are one vertex.
  const std::vector<std::uint32_t> weld = weldExactDuplicates(mesh.vertices);
  // 2. Every used vertex is on the hull's boundary: a hull vertex (its facets from Qhull's
  //    adjacency), or a point in the plane of some facet (a vertex inside a face or on an
  //    edge; being in the hull, it is then on that facet).
  std::vector<std::vector<std::uint32_t>> facets_at(nv);  // by welded index
  std::vector<char> known(nv, 0);
  for (std::size_t f = 0; f < hull.facets.size(); ++f)
    for (std::uint32_t h : hull.facets[f]) {
      if (hull.source_index[h] >= nv) return false;
      const std::uint32_t v = weld[hull.source_index[h]];
      facets_at[v].push_back(static_cast<std::uint32_t>(f));
      known[v] = 1;
    }
  std::size_t scans = 0;
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t) {
      const std::uint32_t v = weld[i];
      if (known[v]) continue;
      known[v] = 1;
      if ((scans += hull.facets.size()) > kFacetScanBudget) return false;
      for (std::size_t f = 0; f < hull.facets.size(); ++f)
        if (inPlane(f, mesh.vertices[v])) facets_at[v].push_back(static_cast<std::uint32_t>(f));
      if (facets_at[v].empty()) return false;  // strictly inside the hull
    }
  // 3. Closed and oriented: each directed edge once, and its reverse once.
  std::unordered_map<std::uint64_t, int> edges;
  edges.reserve(3 * mesh.triangles.size());
  auto key = [](std::uint32_t i, std::uint32_t j) { return (std::uint64_t(i) << 32) | j; };
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = weld[t[k]], j = weld[t[(k + 1) % 3]];
      if (i == j) return false;
      if (++edges[key(i, j)] > 1) return false;
    }
  for (const auto& entry : edges) {
    const std::uint64_t e = entry.first;
    if (edges.find((e << 32) | (e >> 32)) == edges.end()) return false;  // (j, i) of (i, j)
  }
  // 4. Each triangle in a facet plane, facing outwards; 5. total area.
  double mesh_area = 0, largest_off_plane = 0;
  int side = 0;  // +1: every triangle faces outwards, −1: every one inwards (either is a cover)
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    mesh_area += 0.5 * n.norm();
    bool found = false;
    for (std::uint32_t f : facets_at[weld[t[0]]]) {
      if (inPlane(f, a) && inPlane(f, b) && inPlane(f, c)) {
        largest_off_plane = std::max({largest_off_plane, offPlane(f, a), offPlane(f, b), offPlane(f, c)});
        const double facing = hull.facet_normals[f].dot(n);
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
  if (!(std::abs(mesh_area - hull_area) <= kRelativeTolerance * hull_area)) return false;
  // A triangle is within its vertices' largest distance of its facet's plane (the distance is
  // linear along it); plus the rounding of these products.
  if (deviation) *deviation = largest_off_plane + 4 * std::numeric_limits<double>::epsilon() * size;
  return true;
}

}  // namespace cdist::ccd::detail
