// Preprocessing of the Gauss-map walk: from the hull's triangles, a closed, consistently
// oriented surface (half-edges), per vertex the cyclic fan of edges between facets of
// different normals, and a cube-map table of support vertices to start climbs from.
#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>
#include <limits>
#include <map>

#include "gauss_walk.hpp"

namespace cdist::detail {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

double det3(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// Orients the triangles consistently across shared edges (each edge must have exactly two
// triangles, and the surface must be connected), outward by the sign of the enclosed volume.
// On success fills `mate` (half-edge 3f+k, from tri[f][k] to tri[f][k+1], to the half-edge
// of the other triangle on the same edge). The triangles' given orientation is only a start:
// a sliver triangle may carry the wrong one.
bool orientSurface(std::vector<std::array<std::uint32_t, 3>>& tri, const std::vector<Vec3>& p,
                   std::vector<std::uint32_t>& mate) {
  const std::size_t nh = 3 * tri.size();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edges(nh);
  for (std::size_t h = 0; h < nh; ++h) {
    const std::uint64_t i = tri[h / 3][h % 3], j = tri[h / 3][(h + 1) % 3];
    if (i == j) return false;
    edges[h] = {std::min(i, j) << 32 | std::max(i, j), static_cast<std::uint32_t>(h)};
  }
  std::sort(edges.begin(), edges.end());
  mate.assign(nh, kNone);
  for (std::size_t k = 0; k < nh; k += 2) {
    if (k + 1 >= nh || edges[k].first != edges[k + 1].first) return false;
    if (k + 2 < nh && edges[k + 2].first == edges[k].first) return false;  // non-manifold edge
    mate[edges[k].second] = edges[k + 1].second;
    mate[edges[k + 1].second] = edges[k].second;
  }
  // Propagate an orientation (+1 keep, −1 reverse) over the facet adjacency.
  std::vector<int> orient(tri.size(), 0);
  std::vector<std::uint32_t> stack{0};
  orient[0] = 1;
  std::size_t reached = 1;
  while (!stack.empty()) {
    const std::uint32_t f = stack.back();
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t h = mate[3 * f + k], g = h / 3;
      // The two triangles traverse the edge in the same given direction iff they share tails.
      const bool same = tri[f][k] == tri[g][h % 3];
      const int want = same ? -orient[f] : orient[f];
      if (orient[g] == 0) {
        orient[g] = want, ++reached;
        stack.push_back(g);
      } else if (orient[g] != want) {
        return false;  // not orientable: not the boundary of a solid
      }
    }
  }
  if (reached != tri.size()) return false;
  Vec3 centroid = Vec3::Zero();
  for (const auto& q : p) centroid += q;
  centroid /= static_cast<double>(p.size());
  double volume = 0;
  for (std::size_t f = 0; f < tri.size(); ++f)
    volume += orient[f] * det3(p[tri[f][0]] - centroid, p[tri[f][1]] - centroid, p[tri[f][2]] - centroid);
  if (!(volume != 0)) return false;
  const int global = volume > 0 ? 1 : -1;
  for (std::size_t f = 0; f < tri.size(); ++f)
    if (orient[f] * global < 0) {
      // Reverse by swapping corners 1 and 2; the half-edges k = 0 and 2 trade places
      // (0→1 becomes 0→2 = old half-edge 2 reversed) while half-edge 1 stays.
      std::swap(tri[f][1], tri[f][2]);
      const std::uint32_t h0 = mate[3 * f], h2 = mate[3 * f + 2];
      mate[3 * f] = h2, mate[3 * f + 2] = h0;
      mate[h2] = static_cast<std::uint32_t>(3 * f), mate[h0] = static_cast<std::uint32_t>(3 * f + 2);
    }
  return true;
}

}  // namespace

bool GaussMapWalk::buildFans(const ConvexHull& hull) {
  const std::size_t nv = vertices_.size(), nf = hull.facets.size();
  if (hull.facet_normals.size() != nf || nf < 4) return false;
  std::vector<std::array<std::uint32_t, 3>> tri = hull.facets;
  for (const auto& t : tri)
    for (auto i : t)
      if (i >= nv) return false;
  std::vector<std::uint32_t> mate;
  if (!orientSurface(tri, vertices_, mate)) return false;
  // A sphere: V − E + F = 2, with E = 3F/2 edges.
  if (nf % 2 != 0 || static_cast<long long>(nv) - static_cast<long long>(3 * nf / 2) + static_cast<long long>(nf) != 2)
    return false;

  // Distinct normals (Qt triangles of one merged facet share theirs bit for bit).
  std::vector<std::uint32_t> normal_of(nf);
  std::map<std::array<double, 3>, std::uint32_t> ids;
  std::vector<Vec3> normals;
  for (std::size_t f = 0; f < nf; ++f) {
    const Vec3& n = hull.facet_normals[f];
    if (!n.allFinite() || n.squaredNorm() == 0) return false;
    const auto it = ids.emplace(std::array<double, 3>{n.x(), n.y(), n.z()}, static_cast<std::uint32_t>(normals.size()));
    if (it.second) {
      normals.push_back(n);
      normal_l1_max_ = std::max(normal_l1_max_, n.cwiseAbs().sum());
    }
    normal_of[f] = it.first->second;
  }

  // Half-edge h = 3f + k runs from tri[f][k] to tri[f][k+1]; next(h) is the following one in
  // its triangle. Around a vertex, the rotation h → next(mate(h)) visits its outgoing
  // half-edges; the facet right of h (mate's) is the facet left of the next one.
  const std::size_t nh = 3 * nf;
  auto tail = [&](std::size_t h) { return tri[h / 3][h % 3]; };
  auto head = [&](std::size_t h) { return tri[h / 3][(h % 3 + 1) % 3]; };
  auto next = [&](std::size_t h) { return static_cast<std::uint32_t>(h - h % 3 + (h % 3 + 1) % 3); };
  std::vector<std::uint32_t> first_out(nv, kNone), out_degree(nv, 0);
  for (std::size_t h = 0; h < nh; ++h) first_out[tail(h)] = static_cast<std::uint32_t>(h), ++out_degree[tail(h)];
  auto normalLeft = [&](std::uint32_t h) { return normal_of[h / 3]; };
  auto normalRight = [&](std::uint32_t h) { return normal_of[mate[h] / 3]; };

  // Compressed fans: keep the edges whose two facets have different normals. at_or_after[h]
  // is the kept fan edge at or after half-edge h in its tail's rotation.
  std::vector<std::uint32_t> at_or_after(nh, kNone), offset(nv + 1, 0);
  std::vector<std::uint32_t> kept_he;  // the half-edge of each fan edge
  std::vector<std::uint32_t> rotation;
  for (std::size_t v = 0; v < nv; ++v) {
    offset[v] = static_cast<std::uint32_t>(kept_he.size());
    if (out_degree[v] < 3) return false;  // every hull vertex must be a corner of the surface
    rotation.clear();
    std::uint32_t h = first_out[v];
    do {
      rotation.push_back(h);
      if (rotation.size() > out_degree[v]) return false;
      h = next(mate[h]);
    } while (h != first_out[v]);
    if (rotation.size() != out_degree[v]) return false;  // two fans meet at v: not a manifold
    const std::size_t d = rotation.size();
    std::size_t last_kept = d;
    for (std::size_t k = 0; k < d; ++k)
      if (normalLeft(rotation[k]) != normalRight(rotation[k])) last_kept = k;
    if (last_kept == d) continue;  // inside a flat polygon: never on a silhouette
    // Kept edges in rotation order from rotation[0]; then, walking backwards from the last
    // kept one, each half-edge learns the kept edge at or after it.
    for (std::size_t k = 0; k < d; ++k)
      if (normalLeft(rotation[k]) != normalRight(rotation[k])) kept_he.push_back(rotation[k]);
    std::uint32_t upcoming = static_cast<std::uint32_t>(kept_he.size());  // one past the last
    for (std::size_t step = 0; step < d; ++step) {
      const std::size_t k = (last_kept + d - step) % d;
      if (normalLeft(rotation[k]) != normalRight(rotation[k])) --upcoming;
      at_or_after[rotation[k]] = upcoming;
    }
  }
  offset[nv] = static_cast<std::uint32_t>(kept_he.size());

  const std::size_t ne = kept_he.size();
  fan_head_.resize(ne), fan_next_.resize(ne), fan_nx_.resize(ne), fan_ny_.resize(ne), fan_nz_.resize(ne);
  for (std::size_t e = 0; e < ne; ++e) {
    const std::uint32_t h = kept_he[e];
    fan_head_[e] = head(h);
    fan_next_[e] = at_or_after[next(h)];
    if (fan_next_[e] == kNone) return false;  // cannot happen on a consistent surface
    const Vec3& n = normals[normalRight(h)];
    fan_nx_[e] = n.x(), fan_ny_[e] = n.y(), fan_nz_[e] = n.z();
  }
  fan_offset_ = std::move(offset);
  return true;
}

GaussMapWalk::GaussMapWalk(const ConvexHull& hull, WalkStrategy strategy)
    : vertices_(hull.vertices), neighbor_offset_(hull.neighbor_offsets), neighbors_(hull.neighbors) {
  if (hull.dimension != 3 || vertices_.size() < 4 || neighbor_offset_.size() != vertices_.size() + 1 ||
      !buildFans(hull)) {
    fan_offset_.clear(), fan_head_.clear(), fan_next_.clear(), fan_nx_.clear(), fan_ny_.clear(), fan_nz_.clear();
    return;
  }
  if (strategy == WalkStrategy::Scan) {
    scan_all_ = true;
    return;
  }
  // Bands: 16 × 16 cells per cube face, fewer for a huge hull (building costs 768 × h).
  const double h = static_cast<double>(vertices_.size());
  const int cells = std::max(4, std::min(16, static_cast<int>(std::sqrt(3e7 / (3 * h)))));
  // Auto first estimates the bands from a sample of cells (≈ 6 % of the build): where they
  // would average over half the hull (a box, the prism of a cylinder: every small or
  // prism-like hull) the full build would be thrown away, and it was most of the time a
  // small body took to build (a box 150 µs, a cylinder 1.5 ms). A scan needs no start table.
  if (strategy == WalkStrategy::Auto &&
      (vertices_.size() < kMinBandedVertices || SilhouetteBands::sampledAverage(hull, cells) > 0.5 * h)) {
    scan_all_ = true;
    return;
  }
  // Start table: the support vertex of each cube-map cell's centre direction, each climb
  // starting where the previous one ended (exact on a convex polytope, and only a hint).
  start_.assign(6 * kCells * kCells, 0);
  std::uint32_t v = 0, steps = 0;
  for (int face = 0; face < 6; ++face)
    for (int i = 0; i < kCells; ++i)
      for (int j = 0; j < kCells; ++j) {
        Vec3 u;
        const int axis = face / 2;
        u[axis] = face % 2 ? -1.0 : 1.0;
        u[(axis + 1) % 3] = -1.0 + (2.0 * i + 1.0) / kCells;
        u[(axis + 2) % 3] = -1.0 + (2.0 * j + 1.0) / kCells;
        v = climbFrom(v, u.normalized(), u.normalized().cross(Vec3(0.5377, -0.3132, 0.8029)), steps);
        start_[cellOf(u.normalized())] = v;
      }
  if (strategy == WalkStrategy::Walk) return;
  // Auto gives up on bands averaging over half the hull (which also bounds their memory).
  const std::size_t budget = strategy == WalkStrategy::Bands
                                 ? SIZE_MAX
                                 : static_cast<std::size_t>(0.5 * h) * 3 * static_cast<std::size_t>(cells * cells);
  SilhouetteBands bands(hull, cells, budget);
  if (bands.valid() && (strategy == WalkStrategy::Bands || bands.averageBand() <= 0.5 * h))
    bands_ = std::move(bands);
  else
    scan_all_ = true;
}

}  // namespace cdist::detail
