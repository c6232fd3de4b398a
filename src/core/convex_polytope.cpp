// The known-hull path of RigidModel: a caller who has a convex polytope's boundary (a box, a
// prism) skips Qhull, whose fixed cost is most of a small model's preprocessing; the boundary
// is checked to be that of a convex polytope, as Qhull's output is, since the Gauss-map walk
// relies on it. (Vertices inside a face or an edge are allowed: Qhull keeps such ones too,
// and the walk breaks their ties.)
#include "convex_polytope.hpp"

#include <cdist/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "hull_adjacency.hpp"

namespace cdist::detail {
namespace {

// A vertex may lie this far (relative to the model's size) outside a facet's plane, plus
// the rounding of the test itself (the per-facet tolerance below): far below any real dent.
constexpr double kOutside = 1e-12;
constexpr double kEpsilon = 0x1p-52;
// The convexity check tests every vertex against every facet's plane: up to this many tests
// (about 0.1 s). Larger polytopes are refused; the point-set constructor takes them.
constexpr double kMaxChecks = 1e8;

[[noreturn]] void reject(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, "convex polytope: " + what);
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

using DirectedEdge = std::pair<std::uint32_t, std::uint32_t>;  // (tail, head)

// Every edge in exactly one facet each way: a closed, consistently oriented surface in
// which each edge joins two facets.
void checkClosedAndOriented(std::vector<DirectedEdge> directed) {
  std::sort(directed.begin(), directed.end());
  for (std::size_t k = 0; k + 1 < directed.size(); ++k)
    if (directed[k] == directed[k + 1])
      reject("edge " + std::to_string(directed[k].first) + " -> " + std::to_string(directed[k].second) +
             " is in two facets in the same direction (the facets must be oriented alike and each edge shared by two)");
  for (const auto& e : directed)
    if (!std::binary_search(directed.begin(), directed.end(), DirectedEdge{e.second, e.first}))
      reject("edge " + std::to_string(e.first) + " -> " + std::to_string(e.second) + " has no facet with the edge " +
             std::to_string(e.second) + " -> " + std::to_string(e.first) +
             " (the surface must be closed and its facets oriented alike)");
}

}  // namespace

ConvexHull hullOfConvexPolytope(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<std::uint32_t, 3>>& facets) {
  const std::size_t n = vertices.size(), m = facets.size();
  if (n < 4) reject("needs at least 4 vertices, has " + std::to_string(n));
  if (double(n) * double(m) > kMaxChecks)
    reject(std::to_string(n) + " vertices and " + std::to_string(m) +
           " facets are too many to check (vertices x facets at most 1e8); build the model from its points instead");
  Vec3 lo = vertices[0], hi = lo;
  for (const Vec3& v : vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec3 mid = 0.5 * (lo + hi);
  const double size = (hi - lo).maxCoeff();

  std::vector<std::uint32_t> order(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  auto before = [&](std::uint32_t a, std::uint32_t b) {
    return std::lexicographical_compare(vertices[a].data(), vertices[a].data() + 3, vertices[b].data(), vertices[b].data() + 3);
  };
  std::sort(order.begin(), order.end(), before);
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (vertices[order[k]] == vertices[order[k + 1]])
      reject("vertices " + std::to_string(std::min(order[k], order[k + 1])) + " and " +
             std::to_string(std::max(order[k], order[k + 1])) + " coincide");

  // The geometric checks in units of the model's size about its centre, so that they do not
  // depend on its scale (cross products of a model 1e-140 wide would underflow). Centring
  // rounds each coordinate by up to ε |v|: a model far from the origin gets that much slack.
  std::vector<Vec3> unit(n);
  double reach = 0;
  for (std::size_t i = 0; i < n; ++i) unit[i] = (vertices[i] - mid) / size, reach = std::max(reach, vertices[i].cwiseAbs().maxCoeff());
  const double centring = 8 * kEpsilon * reach / size;

  ConvexHull hull;
  hull.dimension = 3;
  hull.vertices = vertices;
  hull.source_index.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) hull.source_index[i] = i;
  hull.facets = facets;
  hull.facet_normals.resize(m);
  std::vector<DirectedEdge> directed;
  directed.reserve(3 * m);
  std::vector<bool> used(n, false);
  // Per facet, how far a vertex may be outside its plane: kOutside, the centring's rounding,
  // and that of the normal, whose direction is good to about ε L² / |cross| (L its longest
  // edge; a sliver's plane means little, and Qhull's hulls have slivers).
  std::vector<double> tolerance(m);
  for (std::size_t f = 0; f < m; ++f) {
    const auto& t = facets[f];
    if (t[0] >= n || t[1] >= n || t[2] >= n) reject("facet " + std::to_string(f) + " names a vertex out of range");
    const Vec3 normal = (unit[t[1]] - unit[t[0]]).cross(unit[t[2]] - unit[t[0]]);
    if (!(normal.norm() > 0) || !normal.allFinite()) reject("facet " + std::to_string(f) + " has no area");
    hull.facet_normals[f] = normal.normalized();
    double longest = 0;
    for (int k = 0; k < 3; ++k) {
      directed.push_back({t[k], t[(k + 1) % 3]});
      used[t[k]] = true;
      longest = std::max(longest, (unit[t[(k + 1) % 3]] - unit[t[k]]).squaredNorm());
    }
    tolerance[f] = kOutside + centring + 64 * kEpsilon * longest / normal.norm();
  }
  checkClosedAndOriented(directed);
  for (std::size_t i = 0; i < n; ++i)
    if (!used[i]) reject("vertex " + std::to_string(i) + " is in no facet");
  // A sphere: V − E + F = 2, with E = 3F/2 edges (each in two facets).
  const long long euler = static_cast<long long>(n) - static_cast<long long>(directed.size() / 2) + static_cast<long long>(m);
  if (euler != 2)
    reject("V - E + F = " + std::to_string(euler) + ", not 2 (the facets must form one closed surface without handles)");

  // Convex, facets facing out: every vertex on the inner side of every facet's plane.
  double volume = 0;
  for (std::size_t f = 0; f < m; ++f) {
    const Vec3& normal = hull.facet_normals[f];
    const Vec3& a = unit[facets[f][0]];
    const double offset = normal.dot(a);
    for (std::size_t i = 0; i < n; ++i) {
      const double outside = normal.dot(unit[i]) - offset;
      if (outside > tolerance[f])
        reject("vertex " + std::to_string(i) + " is " + number(outside * size) + " outside the plane of facet " +
               std::to_string(f) + " (the polytope must be convex, its facets counter-clockwise seen from outside)");
    }
    volume += a.dot(unit[facets[f][1]].cross(unit[facets[f][2]]));
  }
  if (!(volume > 0)) reject("the facets enclose no volume");

  std::vector<Edge> edges;
  edges.reserve(directed.size() / 2);
  for (const auto& e : directed)
    if (e.first < e.second) edges.push_back(e);
  setAdjacency(hull, edges);
  return hull;
}

}  // namespace cdist::detail
