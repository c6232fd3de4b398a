#pragma once
// Internal: walking on the Gauss map of the convex hull (C-DIST paper, §4.3) to find the hull
// vertex farthest from a line — η of Eq. 3 — without looking at every hull vertex.
//
// The method. Let the line pass through a with unit direction ω, and let P be the projection
// onto the plane ⊥ ω. The squared distance of a point p to the line is ‖P(p − a)‖², a convex
// function of P p, so over the hull it is maximal at a vertex of the convex polygon P(hull)
// (the farthest point of a convex polygon from any point is one of its corners). The hull
// vertices that project to corners of that polygon are on the silhouette of the hull seen
// along ω: a vertex is there exactly when its normal cone (on the Gauss map: the spherical
// polygon spanned by the normals of its facets) meets the great circle ⊥ ω, i.e. when among
// its facets some face ω (n·ω > 0) and some do not. The facets facing ω form a disk on the
// hull's surface (the part seen from far away along ω); its boundary — the silhouette loop —
// is a closed chain of edges, each between a front and a back facet, through every silhouette
// vertex. The walk
//   1. climbs to the support vertex v of a direction u ⊥ ω (steepest ascent of u·p over the
//      vertex adjacency: on a convex polytope a local maximum of a linear function is global);
//      u lies in v's normal cone and u·ω = 0, so v's facets include front and back ones;
//   2. follows the silhouette loop from v: at each vertex, rotate through its front facets to
//      the next edge whose other side is a back facet, step along it, evaluate the distance;
//   3. stops when the loop closes. The answer is the best distance on the loop.
// The loop is typically O(√h) of the h hull vertices, so the walk visits far fewer than a scan.
// Walking only toward increasing distance would NOT be exact (the farthest-point function on a
// convex polygon is not unimodal), so the whole loop is evaluated.
//
// Degenerate configurations, and why the answer stays exact.
//  - Facets parallel to ω (n·ω = 0 exactly, e.g. a cube seen along an axis), ω through a
//    vertex or along an edge: the sign of n·ω is computed exactly (gauss_walk_sign.hpp), and a
//    zero is resolved by one consistent symbolic perturbation ω' = ω + εe_x + ε²e_y + ε³e_z.
//    The front set is then the front set of the genuine direction ω', a proper disk, and the
//    loop is the silhouette along ω'. It contains a vertex farthest from the line along ω' for
//    every small ε > 0; being a fixed finite set while the distances are continuous in ε, it
//    contains a vertex farthest from the line along ω itself (ε → 0).
//  - Coplanar facets (Qhull's Qt triangulation of a merged facet, all with the same normal):
//    the edges between facets with equal normals can never be on a silhouette, so they are
//    removed at preprocessing; the walk steps over whole polygons.
//  - The climb breaks exact ties of u·p (an edge or facet parallel to ω, e.g. a prism seen
//    along its axis, where the top and bottom corners tie) as the perturbed ω' would, and as
//    u ⊥ ω holds only to rounding, a climb that stops beside the silhouette looks at its
//    neighbours; failing that, other directions u are tried. If no start is found, if the loop
//    does not close within the number of fan edges, or if the hull's facets do not form a
//    closed oriented sphere (a Qhull failure: checked at preprocessing), the query scans —
//    counted by scanFallbacks(); the tests require zero on every model they use.
//  - Hulls of dimension 0, 1 or 2 (a point, a segment, a polygon; no facets) are scanned: they
//    have few vertices, and a polygon seen along ω is in general its own silhouette.
//
// Two strategies. The walk's cost is a chain of dependent loads and unpredictable branches
// per silhouette vertex (≈ 35 ns here; on the dragon's 2,536 hull vertices: 97 silhouette
// vertices, ≈ 3.5 µs against ≈ 5 µs for a scan). Its fast path, SilhouetteBands
// (gauss_walk_bands.hpp), precomputes per cube-map cell of directions ω the union of the
// silhouettes over the cell, and a query scans that list (≈ 280 vertices, ≈ 0.7–0.9 µs on
// the dragon: 5–7× faster than the scan). The walk never beats both: where the silhouette is a
// large part of the hull (tiny or prism-like hulls) a plain scan, at ≈ 1.5 ns per vertex, is
// faster still. So WalkStrategy::Auto uses the bands unless they average more than half the
// hull, and scans there; Walk remains selectable (and tested) as the paper's method.
//
// Queries allocate nothing and change nothing: they may run on many threads at once.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <cdist/hull.hpp>

#include "gauss_walk_bands.hpp"
#include "candidate.hpp"

namespace cdist::detail {

/// How GaussMapWalk answers queries on a dimension-3 hull.
enum class WalkStrategy {
  Auto,   ///< silhouette bands, or a plain scan if the bands average over half the hull
  Walk,   ///< walk the silhouette loop
  Bands,  ///< scan the silhouette band of the direction's cell
  Scan,   ///< scan every hull vertex
};

/// What one walk did (for tests and diagnostics).
struct WalkStats {
  std::uint32_t evaluated = 0;  ///< vertices whose distance was evaluated
  std::uint32_t climbed = 0;    ///< steps of the ascent to the starting silhouette vertex
  std::uint32_t starts = 0;     ///< directions u tried before a silhouette vertex was found
  bool scanned = false;         ///< the query was answered by a scan of all hull vertices
};

/// The farthest hull vertex from a line, by walking the silhouette on the Gauss map (or by
/// scanning the precomputed silhouette band of the line's direction).
class GaussMapWalk {
 public:
  GaussMapWalk() = default;
  /// Preprocesses the hull: a closed oriented surface of its facets, per vertex the cyclic
  /// list of edges between facets of different normals, a table of start vertices, and (by
  /// the strategy) the silhouette bands.
  /// @param[in] hull a hull whose vertices are in the coordinates later queries use.
  explicit GaussMapWalk(const ConvexHull& hull, WalkStrategy strategy = WalkStrategy::Auto);

  /// The largest squared distance of a hull vertex to the line through `a` along the unit
  /// vector `w`, and that vertex's index into hull.vertices. Exact (equal to a scan). A `w`
  /// that is not unit (to 1e-6) or not finite, or an `a` not finite, is answered by a scan.
  /// @param[out] stats if not null, receives what the walk did.
  Candidate maxDistanceToLineSq(const Vec3& a, const Vec3& w, WalkStats* stats = nullptr) const;

  /// True if queries walk the silhouette or scan its band; false if every query scans all
  /// vertices (a hull of dimension below 3, or one whose facets do not form a closed
  /// oriented surface).
  bool walks() const { return !fan_offset_.empty(); }
  /// True if queries scan silhouette bands (gauss_walk_bands.hpp) rather than walk.
  bool usesBands() const { return bands_.valid(); }
  /// The strategy queries use: Walk, Bands or Scan (Scan also when !walks()).
  WalkStrategy strategy() const { return !walks() || scan_all_ ? WalkStrategy::Scan : usesBands() ? WalkStrategy::Bands : WalkStrategy::Walk; }
  /// The bands (empty unless usesBands()).
  const SilhouetteBands& bands() const { return bands_; }

  /// Number of queries, over all instances and threads since the program started, that had
  /// to fall back to a scan although walks() was true (expected: none).
  static std::uint64_t scanFallbacks();

 private:
  static constexpr int kCells = 8;  // cube-map cells per face edge of the start table
  // Below this many hull vertices Auto scans: a band saves too few of them to pay.
  static constexpr std::size_t kMinBandedVertices = 16;

  Candidate scan(const Vec3& a, const Vec3& w) const;
  static constexpr std::uint32_t kNone = 0xffffffffu;

  // Steepest ascent of u·p from vertex v (ties broken consistently with the perturbation
  // of ω = w); `steps` counts the moves.
  std::uint32_t climbFrom(std::uint32_t v, const Vec3& u, const Vec3& w, std::uint32_t& steps) const;
  // Bit i set iff the facet right of fan edge begin + i faces away from w (k ≤ 64 edges).
  std::uint64_t backMask(std::uint32_t begin, std::uint32_t k, const Vec3& w, double tol) const;
  // True iff the facet right of fan edge e faces w.
  bool rightFaces(std::uint32_t e, const Vec3& w, double tol) const;
  // A fan edge of v with a front facet before it and a back facet after it, or kNone.
  std::uint32_t frontToBackEdge(std::uint32_t v, const Vec3& w, double tol) const;
  // At the head of a silhouette edge, resuming at fan edge p (a front facet before it): the
  // first fan edge at or after p with a back facet after it, or kNone.
  std::uint32_t nextSilhouetteEdge(std::uint32_t z, std::uint32_t p, const Vec3& w, double tol) const;
  // Index into start_ of the cube-map cell holding direction u.
  static std::size_t cellOf(const Vec3& u);
  // Builds the fans from the facets; false (nothing usable built) if they do not form a
  // closed oriented sphere with every vertex on it.
  bool buildFans(const ConvexHull& hull);

  std::vector<Vec3> vertices_;
  // Vertex adjacency for climbing (as ConvexHull::neighbors).
  std::vector<std::uint32_t> neighbor_offset_, neighbors_;
  // The largest Σ|n_i| of a facet normal (for the sign filter).
  double normal_l1_max_ = 0.0;
  // Fans, structure of arrays: the edges leaving vertex v are [fan_offset_[v], fan_offset_[v+1])
  // in cyclic order, only those between facets of different normals; per edge the vertex at
  // its other end, the normal of the facet after it in the cyclic order, and `next`: at the
  // head, the fan edge that continues the rotation from the facet before this edge (where a
  // walk arriving along this edge resumes). Empty fan_offset_: every query scans.
  std::vector<std::uint32_t> fan_offset_, fan_head_, fan_next_;
  std::vector<double> fan_nx_, fan_ny_, fan_nz_;
  SilhouetteBands bands_;
  bool scan_all_ = false;  // Auto found the bands too large, or Scan was asked for
  // Support vertex of the centre direction of each cell of a cube map (6 × kCells²).
  std::vector<std::uint32_t> start_;
};

}  // namespace cdist::detail
