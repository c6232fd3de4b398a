#pragma once
// A certified lower bound on the distance of two placed bodies from their convex hulls: for
// any unit direction d, dist(A, B) ≥ min over A of d·a − max over B of d·b (a separating
// slab), minus the inflation radii. GJK (Gilbert–Johnson–Keerthi, with Johnson's exhaustive
// sub-simplex solver) only chooses a good d; the bound itself is exact support values
// (every hull vertex is scanned), so it holds however GJK converges.
#include <cdist/hull.hpp>
#include <cdist/pose.hpp>

#include <cstdint>
#include <vector>

namespace cdist::ccd::detail {

/// Hull vertices of one body (body frame), as three coordinate arrays, with the hull's edge
/// graph for hill climbing.
struct SupportPoints {
  std::vector<double> x, y, z;
  std::vector<std::uint32_t> offsets, neighbors;  // edge graph (empty: scan every vertex)
  SupportPoints() = default;
  /// From a hull (its vertices and vertex adjacency). Hulls of fewer than 48 vertices, or of
  /// dimension < 3, are scanned; larger ones climbed along edges.
  explicit SupportPoints(const ConvexHull& hull);
  /// Index of a point maximising n·p (n in the body frame). `hint` (in/out) is where the
  /// climb starts and receives the answer: a linear function on a convex polytope has no
  /// local maximum along edges that is not global, so the climb ends at a maximiser.
  std::uint32_t support(const Vec3& n, std::uint32_t& hint) const;
  /// The same by scanning every vertex (the reference).
  std::uint32_t scan(const Vec3& n) const;
  Vec3 point(std::uint32_t i) const { return Vec3(x[i], y[i], z[i]); }
};

/// The result of hullGap.
struct HullGap {
  double lower = 0.0;   ///< certified lower bound of the distance of the hulls' point sets (≥ 0)
  /// The unit direction d of the slab that certifies `lower` (from B to A): min over A of
  /// d·a − max over B of d·b = lower. Zero when lower = 0.
  Vec3 direction = Vec3::Zero();
  /// An upper bound of the hulls' distance: the length of a point of conv(A) − conv(B) (GJK's
  /// iterate), 0 when GJK proved the hulls overlap. Within 0.1 % of `lower` when GJK converged.
  double upper = 1e300;
  double vertex_pair = 1e300;  ///< the smallest distance of a pair of support vertices met (an
                               ///< upper bound of the point sets' distance)
  Vec3 point_a = Vec3::Zero(), point_b = Vec3::Zero();  ///< that pair (world)
  /// Closest points of the hulls (world) at distance `upper` (unless the hulls overlap):
  /// GJK's, or the vertex pair when that is closer.
  Vec3 hull_a = Vec3::Zero(), hull_b = Vec3::Zero();
};

/// GJK's closest points of two cores' hulls (`gap`) moved towards each other along the line
/// between them by the bodies' inflation radii ra and rb: onto the surfaces of core ⊕ ball
/// when the cores are more than ra + rb apart (then the points' distance is upper − ra − rb).
inline void inflatedPoints(const HullGap& gap, double ra, double rb, Vec3& pa, Vec3& pb) {
  const Vec3 d = gap.hull_b - gap.hull_a;
  const double len = d.norm();
  const Vec3 u = len > 0 ? Vec3(d / len) : Vec3::Zero();
  pa = gap.hull_a + ra * u, pb = gap.hull_b - rb * u;
}

/// GJK's last simplex (support-vertex index pairs), kept between calls: rebuilt at the new
/// poses it starts the next call next to the answer when the bodies moved little.
struct GjkSimplex {
  int n = 0;  ///< number of vertices (0: none yet)
  std::uint32_t a[4] = {0, 0, 0, 0}, b[4] = {0, 0, 0, 0};
};

/// The lower bound for the point sets pa (placed by qa) and pb (placed by qb). `start` is a
/// first guess of a point of A − B (e.g. the difference of the bounding centres).
/// `hint_a`, `hint_b` (in/out): support vertices to start climbing from (0 the first time).
/// `warm` (in/out, optional): the previous call's simplex; when it has vertices, GJK starts
/// from it instead of `start`. The bound is certified either way (exact support values).
HullGap hullGap(const SupportPoints& pa, const Pose& qa, const SupportPoints& pb, const Pose& qb, const Vec3& start,
                std::uint32_t& hint_a, std::uint32_t& hint_b, GjkSimplex* warm = nullptr);

}  // namespace cdist::ccd::detail
