// Convex covers of meshes and their distance lower bound (convex_cover.hpp).
#include "convex_cover.hpp"

#include "body_impl.hpp"
#include "distance.hpp"

#include <cdist/hull.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdist::ccd::detail {

namespace {

// The ball about the centre of the points' bounding box through the farthest point, widened
// by a relative 1e-12 so that rounding in the distance cannot leave a vertex outside it.
void boundingBall(const std::vector<Vec3>& points, Vec3& center, double& radius) {
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  center = 0.5 * (lo + hi);
  double r2 = 0.0;
  for (const Vec3& p : points) r2 = std::max(r2, (p - center).squaredNorm());
  radius = std::sqrt(r2) * (1 + 1e-12) + 1e-300;
}

}  // namespace

int coverPartsFor(std::size_t triangles) {
  // About 200 triangles per part, at least 8 parts and at most kMaxParts: the part hulls stay
  // small enough for a GJK of a few µs, while most pairs of parts are culled by their balls.
  // (Tuned on bench/ccd and bench/robot: 50 or 100 triangles per part save a few more exact
  // distances but cost more than they save; 400 saves no more than 200.)
  if (triangles < 64) return 1;
  std::size_t parts = 8;
  while (parts < static_cast<std::size_t>(ConvexCover::kMaxParts) && parts * 200 < triangles) parts *= 2;
  return static_cast<int>(parts);
}

ConvexCover::ConvexCover(const SupportPoints& hull, const Vec3& center, double radius) {
  Node root;
  root.center = center, root.radius = radius, root.part = 0;
  nodes_.push_back(root);
  parts_.push_back(hull);
}

ConvexCover::ConvexCover(const Mesh& mesh, int max_parts, int min_triangles) {
  if (mesh.triangles.empty()) return;
  max_parts = std::clamp(max_parts, 1, kMaxParts);
  std::vector<std::uint32_t> triangles(mesh.triangles.size());
  std::vector<Vec3> centroids(mesh.triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& f = mesh.triangles[i];
    triangles[i] = static_cast<std::uint32_t>(i);
    centroids[i] = (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0;
  }
  nodes_.reserve(2 * static_cast<std::size_t>(max_parts));
  nodes_.emplace_back();
  build(0, mesh, centroids, triangles, 0, triangles.size(), max_parts, std::max(1, min_triangles));
}

// Fills the node nodes_[index] (already there) with triangles[begin, end).
void ConvexCover::build(int index, const Mesh& mesh, const std::vector<Vec3>& centroids,
                        std::vector<std::uint32_t>& triangles, std::size_t begin, std::size_t end, int parts_left,
                        int min_triangles) {
  const std::size_t count = end - begin;
  const bool leaf = parts_left <= 1 || count < 2 * static_cast<std::size_t>(min_triangles);
  // The node's points: its triangles' corners (each once for a leaf, whose hull Qhull builds).
  std::vector<Vec3> points;
  points.reserve(3 * count);
  if (leaf) {
    std::vector<std::uint32_t> corners;
    corners.reserve(3 * count);
    for (std::size_t i = begin; i < end; ++i)
      for (std::uint32_t v : mesh.triangles[triangles[i]]) corners.push_back(v);
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    for (std::uint32_t v : corners) points.push_back(mesh.vertices[v]);
  } else {
    for (std::size_t i = begin; i < end; ++i)
      for (std::uint32_t v : mesh.triangles[triangles[i]]) points.push_back(mesh.vertices[v]);
  }
  boundingBall(points, nodes_[index].center, nodes_[index].radius);
  if (leaf) {
    nodes_[index].part = static_cast<int>(parts_.size());
    parts_.emplace_back(computeConvexHull(points));
    return;
  }
  // Split at the median centroid along the widest axis of the centroids' box.
  Vec3 lo = centroids[triangles[begin]], hi = lo;
  for (std::size_t i = begin; i < end; ++i) lo = lo.cwiseMin(centroids[triangles[i]]), hi = hi.cwiseMax(centroids[triangles[i]]);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::size_t mid = begin + count / 2;
  std::nth_element(triangles.begin() + static_cast<std::ptrdiff_t>(begin),
                   triangles.begin() + static_cast<std::ptrdiff_t>(mid),
                   triangles.begin() + static_cast<std::ptrdiff_t>(end),
                   [&](std::uint32_t s, std::uint32_t t) { return centroids[s][axis] < centroids[t][axis]; });
  const int first = static_cast<int>(nodes_.size());
  nodes_[index].first_child = first;
  nodes_.resize(nodes_.size() + 2);  // the two children side by side
  build(first, mesh, centroids, triangles, begin, mid, parts_left / 2, min_triangles);
  build(first + 1, mesh, centroids, triangles, mid, end, parts_left - parts_left / 2, min_triangles);
}

CoverGap coverGap(const ConvexCover& a, const Pose& qa, const ConvexCover& b, const Pose& qb, double give_up_below) {
  CoverGap out;
  const auto& na = a.nodes();
  const auto& nb = b.nodes();
  // Support-vertex hints per part: a part met in several pairs climbs from its last answer.
  std::uint32_t hint_a[ConvexCover::kMaxParts] = {}, hint_b[ConvexCover::kMaxParts] = {};
  struct Pending {
    int a, b;
    double gap;  // of the two balls: a lower bound of every part pair below
  };
  // Depth-first, nearer child pair first; each split pushes two, so the stack holds at most
  // two per level of the two trees together.
  Pending stack[4 * ConvexCover::kMaxParts];
  int top = 0;
  auto ballGap = [&](int i, int j) {
    return ((qa * na[i].center) - (qb * nb[j].center)).norm() - na[i].radius - nb[j].radius;
  };
  double lower = std::numeric_limits<double>::infinity();
  stack[top++] = {0, 0, ballGap(0, 0)};
  while (top > 0) {
    const Pending p = stack[--top];
    if (p.gap >= lower) continue;  // every part pair below is at least this far apart
    const ConvexCover::Node& x = na[p.a];
    const ConvexCover::Node& y = nb[p.b];
    if (x.first_child < 0 && y.first_child < 0) {
      const Vec3 start = qa * x.center - qb * y.center;
      const HullGap g = hullGap(a.parts()[x.part], qa, b.parts()[y.part], qb, start, hint_a[x.part], hint_b[y.part]);
      ++out.part_pairs;
      if (g.vertex_pair < out.vertex_pair) out.vertex_pair = g.vertex_pair, out.point_a = g.point_a, out.point_b = g.point_b;
      lower = std::min(lower, g.lower);
      if (lower < give_up_below) return out;  // complete = false
      continue;
    }
    // Open the node with the larger ball (a leaf cannot be opened).
    const bool open_a = y.first_child < 0 || (x.first_child >= 0 && x.radius >= y.radius);
    Pending c0, c1;
    if (open_a) {
      c0 = {x.first_child, p.b, ballGap(x.first_child, p.b)};
      c1 = {x.first_child + 1, p.b, ballGap(x.first_child + 1, p.b)};
    } else {
      c0 = {p.a, y.first_child, ballGap(p.a, y.first_child)};
      c1 = {p.a, y.first_child + 1, ballGap(p.a, y.first_child + 1)};
    }
    if (c0.gap > c1.gap) std::swap(c0, c1);
    if (c1.gap < lower) stack[top++] = c1;
    if (c0.gap < lower) stack[top++] = c0;
  }
  out.complete = true;
  out.lower = std::max(0.0, lower);
  return out;
}

CoverTurn coverTurn(const Body::Impl& a, const Pose& qa, const Body::Impl& b, const Pose& qb, double delta,
                    double upper, double margin) {
  // Below this gap (before slack) the bound could not serve, and the search may stop.
  const double threshold = upper < 1e300 ? std::max(delta, kCoverShare * upper) : delta;
  const double inflation = a.inflation + b.inflation;
  const double slack = inflation + margin;
  CoverTurn turn;
  turn.gap = coverGap(a.cover, qa, b.cover, qb, threshold + slack);
  if (!turn.gap.complete) return turn;
  turn.lower = turn.gap.lower - slack;
  const bool cylinder_a = a.kind == ShapeKind::Cylinder, cylinder_b = b.kind == ShapeKind::Cylinder;
  // Without the cylinder's case a cylinder spinning near a non-convex mesh took an exact
  // distance at most turns (102 in 141 in an audit's scene).
  if (!cylinder_a && !cylinder_b)
    upper = std::min(upper, turn.gap.vertex_pair - inflation);
  else if (cylinder_a != cylinder_b && turn.lower > delta)
    upper = std::min(upper, cylinder_a ? pointToBody(a, qa, turn.gap.point_b) - b.inflation
                                       : pointToBody(b, qb, turn.gap.point_a) - a.inflation);
  turn.steps = turn.lower > delta && turn.lower >= kCoverShare * upper;
  return turn;
}

}  // namespace cdist::ccd::detail
