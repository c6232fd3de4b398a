#pragma once
// The step that the separating slabs of the near triangle pairs of two meshes (or of a mesh's
// near triangles and a primitive) allow.
//
// Near contact the loop's plain step is the distance left over the bodies' whole speed: a
// bunny sliding 2e-4 above bumpy ground advances by about 2e-4 of its motion per turn, though
// it moves almost parallel to the ground. Each pair of triangles (a of A, b of B) has its own
// separating slab: the unit d from the closest point of b to that of a, and the gap
//     g = min over a of d·x − max over b of d·y  (≤ the triangles' distance; exact support
// values of the corners, so it holds however the closest points were rounded). slab_bound.hpp
// bounds how fast such a slab can close: by the speed along d and by the rotation's part
// across d, so sliding and spinning about the contact normal cost it little.
//
// For a target step T, a pair of nodes of the two OBBRSS trees whose RSS distance is at least
// λ_A(T) + λ_B(T) + δ/2 (plus the rounding margin) keeps all its triangle pairs δ/2 apart over
// [t, t + T]: it is pruned. Every triangle pair left gets its slab's own step, and T shrinks to
// the smallest of them (the pruning done for a longer T holds for a shorter one). What is left
// is a step over which every triangle pair, hence the two meshes, stays δ/2 apart.
#include <cdist/ccd/bounds.hpp>
#include <cdist/pose.hpp>

#include "body_impl.hpp"
#include "slab_bound.hpp"

namespace cdist::ccd::detail {

/// What triangleSlabStep is given besides the two placed meshes.
struct TriangleSlabQuery {
  const MotionBound* bound_a = nullptr;  ///< the bodies' unprojected bounds (node pruning)
  const MotionBound* bound_b = nullptr;
  const SlabMotion* slab_a = nullptr;    ///< their motions' axes and velocities (slabs)
  const SlabMotion* slab_b = nullptr;
  BoundKind kind = BoundKind::Displacement;
  double delta = 0.0;     ///< δ: every slab must keep δ/2
  double margin = 0.0;    ///< rounding margin of the distances at these poses (subtracted)
  double floor = 0.0;     ///< a step already certified: below it the search gives up
  double target = 0.0;    ///< the longest step wanted (> floor)
  int max_leaf_pairs = 0; ///< give up after measuring this many triangle pairs
};

/// The result of triangleSlabStep.
struct TriangleSlabStep {
  /// A step ≤ target over which every triangle pair stays δ/2 apart, or `floor` when the
  /// search gave up (a slab that allows no more than the floor, or too many near pairs).
  double step = 0.0;
  bool improved = false;  ///< step > floor
  bool over_budget = false;  ///< gave up after max_leaf_pairs (the target reached too many pairs)
  int leaf_pairs = 0;     ///< triangle pairs measured
  int node_pairs = 0;     ///< bounding-volume pairs measured
};

/// The step that the slabs of the near triangle pairs of mesh A (triangles `a`, placed by qa)
/// and mesh B allow, from the poses at the current time (see the file comment). Node pairs
/// are also pruned by the slab along the normal of the thinner node's rectangle.
TriangleSlabStep triangleSlabStep(const BvhModel& a, const Pose& qa, const BvhModel& b, const Pose& qb,
                                  const TriangleSlabQuery& query);

/// The same for a mesh (triangles `mesh`, placed by q_mesh) and a primitive (`shape`, placed by
/// q_shape; its intervals along a direction by its closed-form support function): one tree,
/// node pairs against the shape's bounding ball and along the node's rectangle normal, each
/// triangle against the shape along their closest points' direction or the triangle's normal.
/// `mesh_is_a`: whether the mesh is the loop's body A (the query's bounds are A's, B's).
TriangleSlabStep triangleShapeSlabStep(const BvhModel& mesh, const Pose& q_mesh, const Body::Impl& shape,
                                       const Pose& q_shape, bool mesh_is_a, const TriangleSlabQuery& query);

/// When a loop tries the slabs, and how far it aims (the state of one query). A try costs
/// one to a few exact distances, so it is made only where it can pay:
///   - the forecast: the bodies move mostly across the normal of their closest points
///     (sliding, spinning about it) — the step of the one slab through the closest points,
///     with the distance as its gap, is at least kWorth times the plain step (a forecast, not
///     a bound: that slab need not separate non-convex bodies);
///   - a try that did not lengthen the step kWorth times is not repeated at the next turn,
///     nor after 2, 4, … failures in a row at the next 2, 4, … turns (up to 64);
///   - the target is kReach times the plain step or the last slab step times 2 (kReach if no
///     pair limited that try), whichever is longer, but below half of a target that reached
///     more than kPairs triangle pairs, until a try finishes with three quarters of that
///     budget left.
class SlabSchedule {
 public:
  static constexpr double kReach = 8.0;
  static constexpr int kPairs = 512;
  static constexpr double kWorth = 3.0;

  /// Whether to try at this turn, after an exact distance whose closest points are
  /// `point_a`, `point_b` (world) and whose certified budget (lower bound − δ/2) gives the
  /// plain step `step` < `remaining`. A turn skipped while backing off is counted here.
  bool tryNow(const SlabMotion& a, const SlabMotion& b, BoundKind kind, const Vec3& point_a, const Vec3& point_b,
              double budget, double step, double remaining);
  /// The target of a try from the plain step `step`.
  double target(double step, double remaining) const;
  /// Takes the outcome of a try (made with `query`) into account.
  void record(const TriangleSlabQuery& query, const TriangleSlabStep& outcome);

 private:
  double last_step_ = 0.0;
  bool last_reached_target_ = false;  // no pair limited the last try
  double ceiling_ = 1e300;
  int backoff_ = 0, wait_ = 0;
};

}  // namespace cdist::ccd::detail
