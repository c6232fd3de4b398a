// Convex hull with Qhull's reentrant API, with the degenerate cases (a point, a segment, a
// polygon) resolved before Qhull sees them, and coordinates centred for accuracy far from
// the origin.
#include <cdist/error.hpp>
#include <cdist/hull.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "hull_adjacency.hpp"

namespace cdist {
namespace {

using detail::Edge;
using detail::setAdjacency;

// Points this close (relative to the model's extent) to the affine span of the others are
// treated as lying in it; dropping them changes any DISP by at most this fraction of the size.
constexpr double kFlatness = 1e-13;

std::size_t farthestFrom(const std::vector<Vec3>& p, const Vec3& origin) {
  std::size_t best = 0;
  double best_d = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = (p[i] - origin).squaredNorm();
    if (d > best_d) best_d = d, best = i;
  }
  return best;
}

void addVertex(ConvexHull& hull, const std::vector<Vec3>& input, std::size_t index) {
  hull.vertices.push_back(input[index]);
  hull.source_index.push_back(static_cast<std::uint32_t>(index));
}

// Convex polygon of coplanar points (Andrew's monotone chain in plane coordinates).
void planarHull(const std::vector<Vec3>& centred, const std::vector<Vec3>& input, const Vec3& u, const Vec3& v,
                ConvexHull& hull) {
  const std::size_t n = centred.size();
  std::vector<std::pair<double, double>> uv(n);
  for (std::size_t i = 0; i < n; ++i) uv[i] = {centred[i].dot(u), centred[i].dot(v)};
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return uv[a] < uv[b]; });
  // Is b not strictly left of the line o → a? A cross product within its own rounding error
  // counts as 0 (rounding would otherwise make every point of a straight edge a corner). The
  // tolerance is that of one evaluation only: a geometric one (points within a distance of
  // the line) let a chain of pops drift, each point dropped against the previous survivor,
  // and an arc of 2000 points lost all but 3 (a DISP error 70× the contract's).
  auto notLeft = [&](std::uint32_t o, std::uint32_t a, std::uint32_t b) {
    const double ax = uv[a].first - uv[o].first, ay = uv[a].second - uv[o].second;
    const double bx = uv[b].first - uv[o].first, by = uv[b].second - uv[o].second;
    const double cross = ax * by - ay * bx;
    return cross <= 8 * 0x1p-53 * (std::abs(ax * by) + std::abs(ay * bx));
  };
  std::vector<std::uint32_t> chain(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && notLeft(chain[k - 2], chain[k - 1], order[i])) --k;
    chain[k++] = order[i];
  }
  for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && notLeft(chain[k - 2], chain[k - 1], order[i])) --k;
    chain[k++] = order[i];
  }
  chain.resize(k - 1);  // the last equals the first
  for (auto index : chain) addVertex(hull, input, index);
  std::vector<Edge> edges;
  const auto m = static_cast<std::uint32_t>(chain.size());
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t j = (i + 1) % m;
    if (i != j) edges.push_back({std::min(i, j), std::max(i, j)});
  }
  setAdjacency(hull, edges);
}

// Solid hull by Qhull of the points centred[ids[k]]; hull vertices refer to input[ids[k]].
// `centred` may be the centred points under an invertible linear map M with det M > 0 (a
// thin model stretched across, see computeConvexHull): hull vertices, facets and their
// orientation are those of the input, since such maps keep convex combinations and
// orientation, and a facet's normal in input coordinates is Mᵀ n' (n' Qhull's). `to_input_normal`
// is Mᵀ. Returns false (with the hull untouched) if Qhull fails.
bool solidHull(const std::vector<Vec3>& centred_all, const std::vector<std::uint32_t>& ids,
               const std::vector<Vec3>& input, ConvexHull& hull, const Mat3& to_input_normal = Mat3::Identity()) {
  std::vector<Vec3> centred(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) centred[k] = centred_all[ids[k]];
  std::vector<coordT> coords(3 * centred.size());
  for (std::size_t i = 0; i < centred.size(); ++i)
    for (int c = 0; c < 3; ++c) coords[3 * i + c] = centred[i][c];
  qhT qh_storage;
  qhT* qh = &qh_storage;
  // Qhull's messages are not wanted (a failure is handled below). Without a file descriptor
  // left for /dev/null they go to stderr: fclose(nullptr) crashed such a process.
  FILE* discard = std::fopen("/dev/null", "w");
  FILE* errors = discard ? discard : stderr;
  qh_zero(qh, errors);
  char flags[] = "qhull Qt";
  const int exitcode =
      qh_new_qhull(qh, 3, static_cast<int>(centred.size()), coords.data(), False, flags, nullptr, errors);
  bool ok = exitcode == 0;
  if (ok) {
    std::vector<std::int64_t> hull_index(centred.size(), -1);
    vertexT *vertex, **vertexp;
    facetT* facet;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      hull_index[id] = static_cast<std::int64_t>(hull.vertices.size());
      addVertex(hull, input, ids[static_cast<std::size_t>(id)]);
    }
    std::vector<Edge> edges;
    edges.reserve(3 * static_cast<std::size_t>(qh->num_facets));
    FORALLfacets {
      std::array<std::uint32_t, 3> tri{};
      std::array<int, 3> point{};  // Qhull's point ids, for the orientation in its coordinates
      int k = 0;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) {
          point[k] = qh_pointid(qh, vertex->point);
          tri[k] = static_cast<std::uint32_t>(hull_index[point[k]]);
        }
        ++k;
      }
      if (k != 3) continue;
      const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      const Vec3 e1 = centred[point[1]] - centred[point[0]];
      const Vec3 e2 = centred[point[2]] - centred[point[0]];
      if (e1.cross(e2).dot(normal) < 0) std::swap(tri[1], tri[2]);
      hull.facets.push_back(tri);
      hull.facet_normals.push_back((to_input_normal * normal).normalized());
      for (int a = 0; a < 3; ++a) {
        const auto i = tri[a], j = tri[(a + 1) % 3];
        edges.push_back({std::min(i, j), std::max(i, j)});
      }
    }
    setAdjacency(hull, edges);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (discard) std::fclose(discard);
  return ok;
}

// Akl–Toussaint culling: a point strictly inside the hull of some of the points is not a
// hull vertex. The extremes along 26 directions span an inner polytope that holds most
// points of a large scanned model; only the points outside it (or within a small margin of
// its boundary, to stay clear of rounding) go to Qhull. Returns the indices kept.
std::vector<std::uint32_t> cullInterior(const std::vector<Vec3>& c, double extent) {
  std::vector<std::uint32_t> all(c.size());
  std::iota(all.begin(), all.end(), 0u);
  if (c.size() < 4096) return all;  // not worth it
  constexpr int kDirections = 13;   // and their negations
  Vec3 dirs[kDirections];
  int d = 0;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x > 0 || (x == 0 && (y > 0 || (y == 0 && z > 0)))) dirs[d++] = Vec3(x, y, z).normalized();
  std::uint32_t lo[kDirections] = {}, hi[kDirections] = {};
  double lo_v[kDirections], hi_v[kDirections];
  for (int k = 0; k < kDirections; ++k) lo_v[k] = hi_v[k] = dirs[k].dot(c[0]);
  for (std::uint32_t i = 1; i < c.size(); ++i)
    for (int k = 0; k < kDirections; ++k) {
      const double v = dirs[k].dot(c[i]);
      if (v < lo_v[k]) lo_v[k] = v, lo[k] = i;
      if (v > hi_v[k]) hi_v[k] = v, hi[k] = i;
    }
  std::vector<std::uint32_t> extremes(lo, lo + kDirections);
  extremes.insert(extremes.end(), hi, hi + kDirections);
  std::sort(extremes.begin(), extremes.end());
  extremes.erase(std::unique(extremes.begin(), extremes.end()), extremes.end());
  ConvexHull inner;
  if (extremes.size() < 4 || !solidHull(c, extremes, c, inner) || inner.facets.size() < 4) return all;
  // Planes n·x ≤ offset; keep a point unless it is inside every plane by the margin.
  const double margin = 1e-9 * extent;
  const std::size_t f = inner.facets.size();
  std::vector<double> nx(f), ny(f), nz(f), off(f);
  for (std::size_t k = 0; k < f; ++k) {
    const Vec3& n = inner.facet_normals[k];
    nx[k] = n.x(), ny[k] = n.y(), nz[k] = n.z();
    off[k] = n.dot(inner.vertices[inner.facets[k][0]]) - margin;
  }
  std::vector<std::uint32_t> kept;
  kept.reserve(c.size() / 4);
  std::size_t last = 0;  // the plane that let the previous point out: likely to do it again
  for (std::uint32_t i = 0; i < c.size(); ++i) {
    const double x = c[i].x(), y = c[i].y(), z = c[i].z();
    if (nx[last] * x + ny[last] * y + nz[last] * z > off[last]) {
      kept.push_back(i);
      continue;
    }
    for (std::size_t k = 0; k < f; ++k)
      if (nx[k] * x + ny[k] * y + nz[k] * z > off[k]) {
        kept.push_back(i);
        last = k;
        break;
      }
  }
  return kept;
}

}  // namespace

ConvexHull computeConvexHull(const std::vector<Vec3>& points) {
  if (points.empty()) throw Error(ErrorCode::EmptyModel, "convex hull: no points");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw Error(ErrorCode::NonFiniteValue, "convex hull: point " + std::to_string(i) + " is not finite");

  // Centre on the bounding-box midpoint so that a small model far from the origin keeps its
  // precision inside Qhull and in the flatness tests below.
  Vec3 lo = points[0], hi = points[0];
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 mid = 0.5 * (lo + hi);
  std::vector<Vec3> c(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) c[i] = points[i] - mid;

  ConvexHull hull;
  const std::size_t i0 = farthestFrom(c, c[0]);
  const std::size_t i1 = farthestFrom(c, c[i0]);
  const double length = (c[i1] - c[i0]).norm();
  if (!(length > 0)) {  // every point is the same point
    hull.dimension = 0;
    addVertex(hull, points, 0);
    hull.neighbor_offsets = {0, 0};
    return hull;
  }
  const Vec3 axis = (c[i1] - c[i0]) / length;
  // Farthest from the line i0–i1.
  std::size_t i2 = 0;
  double d2 = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3 r = c[i] - c[i0];
    const double d = (r - axis * axis.dot(r)).norm();
    if (d > d2) d2 = d, i2 = i;
  }
  if (d2 <= kFlatness * length) {  // collinear: the segment between the extremes
    hull.dimension = 1;
    addVertex(hull, points, i0);
    addVertex(hull, points, i1);
    hull.neighbor_offsets = {0, 1, 2};
    hull.neighbors = {1, 0};
    return hull;
  }
  const Vec3 normal = axis.cross(c[i2] - c[i0]).normalized();
  double d3 = 0;
  for (const auto& p : c) d3 = std::max(d3, std::abs(normal.dot(p - c[i0])));
  if (d3 <= kFlatness * length) {
    hull.dimension = 2;
    planarHull(c, points, axis, normal.cross(axis), hull);
    return hull;
  }
  hull.dimension = 3;
  // A thin model (a slab or a needle, thinner than kThin of its length across some direction)
  // is stretched across before Qhull sees it: in its own frame (axis, second, normal) the thin
  // extents are scaled up to about the length. Convex-hull vertices and facets do not change
  // under such a map, but Qhull's precision does: on a slab 1e-13…4e-13 of its size thick it
  // returned hulls that missed rim vertices by up to 1e-3 of the size, with no error.
  constexpr double kThin = 1e-6;
  const Vec3 second = normal.cross(axis);  // (axis, second, normal) is right-handed
  double d_second = 0;
  for (const auto& p : c) d_second = std::max(d_second, std::abs(second.dot(p - c[i0])));
  bool built = false;
  if (d3 < kThin * length || d_second < kThin * length) {
    Mat3 frame;  // rows: the frame's axes, each scaled so that its extent is about `length`
    frame.row(0) = axis.transpose();
    frame.row(1) = second.transpose() * (d_second < kThin * length ? length / d_second : 1.0);
    frame.row(2) = normal.transpose() * (d3 < kThin * length ? length / d3 : 1.0);
    // Relative to a point of the model, so that no offset is stretched with it.
    std::vector<Vec3> stretched(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) stretched[i] = frame * (c[i] - c[i0]);
    built = solidHull(stretched, cullInterior(stretched, length), points, hull, frame.transpose());
  } else {
    built = solidHull(c, cullInterior(c, length), points, hull);
  }
  if (!built) {
    // Qhull refused (precision trouble on a nearly degenerate input): keep every distinct
    // point. DISP stays exact (a superset of the hull), walking falls back to a scan.
    hull = ConvexHull{};
    hull.dimension = 3;
    std::vector<std::uint32_t> order(points.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) {
      return std::lexicographical_compare(points[a].data(), points[a].data() + 3, points[b].data(),
                                          points[b].data() + 3);
    });
    for (std::size_t k = 0; k < order.size(); ++k)
      if (k == 0 || points[order[k]] != points[order[k - 1]]) addVertex(hull, points, order[k]);
    hull.neighbor_offsets.assign(hull.vertices.size() + 1, 0);
  }
  return hull;
}

}  // namespace cdist
