#pragma once
/// @file ccd.hpp
/// Certified continuous collision detection of two rigid bodies over τ ∈ [0, 1] by
/// conservative advancement (docs/ccd.md, "The loop"):
///
///     t ← 0
///     repeat
///         s ← a lower bound on the distance of A(t) and B(t)
///         if the distance is ≤ δ (tolerance): contact at t, stop
///         Δ ← the largest step with bound_A(Δ) + bound_B(Δ) ≤ s − δ/2     (bounds.hpp)
///         if t + Δ ≥ 1: free, stop
///         t ← t + Δ
///     until the iteration budget is spent → unresolved at t
///
/// Guarantees (each interval stepped over keeps the bodies at least δ/2 apart):
/// - `Free` is a proof that the bodies do not touch anywhere on [0, 1] (up to the documented
///   distance margin, see CcdChecker::distanceMargin);
/// - for `Contact`, `toc` is never later than the true first contact, and the bodies at `toc`
///   are within δ of each other (FCL's distance there, an upper bound, is ≤ δ);
/// - `InitialContact`: the bodies touch or overlap (or are within δ) at τ = 0, toc = 0;
/// - `Unresolved`: the iteration budget ran out; `collides` is true (a possible collision)
///   and `toc` is the last time proven safe.
///
/// Distances: the separation used to step is a lower bound on the true distance. It comes
/// from a cascade: the bounding balls (‖c_A − c_B‖ − r_A − r_B); a separating-slab bound of
/// the convex hulls (GJK picks the direction, warm-started from the previous turn's simplex;
/// exact support values certify it), used when it is at least half the distance of the
/// closest vertex pair found (far apart) or when it is the bodies' distance — both bodies
/// convex primitives or closed convex meshes (a mesh whose triangles provably cover its
/// hull's boundary, e.g. a convex hull; then GJK's iterate also decides contact, with no
/// exact distance at all); for a non-convex mesh, the distance of its convex parts (hulls of
/// groups of neighbouring triangles, built with the Body) to the other body's, used when it
/// is at least a fifth of a real distance of two body points; then the exact distance —
/// FCL's BVH distance (exact triangle-pair distances, `rel_err = abs_err = 0`) for
/// mesh–mesh; cdist's own traversal of the mesh's BVH for a mesh and a primitive, with exact
/// point/segment/box–triangle distances (sphere, capsule, box) or FCL's GJK on the triangles
/// its bounds cannot prune (cylinder); FCL's GJK for two primitives — minus a safety margin that covers
/// floating-point rounding (distanceMargin()); GJK's own results are certified from below by
/// support gaps along its directions, whatever its tolerance.
///
/// Steps: a ball or slab gap is a gap along one direction d, so it steps with the motion
/// bounds projected on d (only the closing speed along d and the rotation's part across d
/// count; never longer than needed, never shorter than the plain step); the exact distance
/// steps with the plain bounds of bounds.hpp.
///
/// Bodies: meshes are triangle soups (their surface), primitives are solids (as in FCL). A
/// mesh entirely inside a closed mesh at τ = 0 is therefore not a contact, exactly as FCL's
/// discrete collision says.

#include <cdist/ccd/body.hpp>
#include <cdist/ccd/bounds.hpp>
#include <cdist/ccd/motion.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

namespace cdist::ccd {

/// The outcome of a CCD query.
enum class CcdStatus {
  Free,            ///< proven free of contact on [0, 1]
  Contact,         ///< first contact (within the tolerance) at toc > 0
  Unresolved,      ///< iteration budget spent; possibly colliding after toc
  InitialContact,  ///< within the tolerance (touching or overlapping) at τ = 0
};

/// "free", "contact", "unresolved", "initial_contact".
const char* toString(CcdStatus status) noexcept;

/// Settings of a CCD query.
struct CcdOptions {
  BoundKind bound = BoundKind::Displacement;  ///< λ (cdist) or μ (trajectory length)
  double tolerance = 1e-4;  ///< δ > 0: contact is reported once the distance is ≤ δ
  int max_iterations = 10000;  ///< ≥ 1: loop turns and reused steps before "unresolved"
  /// > 0: a time budget for one query, in seconds of the steady clock (+∞: none). Once a
  /// query has run this long it ends "unresolved" at the last time it had certified (never
  /// a false "free"), as when its turns run out. Checked before each turn after the first,
  /// so a query overruns it by at most one turn (one distance evaluation) and always gets
  /// its first turn (a contact at τ = 0 is still found). For a caller that must answer within
  /// a frame: a near-parallel sliding contact between meshes can take many turns.
  double max_seconds = std::numeric_limits<double>::infinity();
  /// Try the swept-set certificate for rotating bodies: a body turning about the axis of its
  /// motion stays within η (its largest distance to that axis) of the axis, inside the
  /// cylinder spanned by its extent along the axis and swept by the axis's own travel,
  /// however many turns it makes; two such sets (or one and a static body's hull) found apart
  /// prove the rest of the interval free in one turn — a body spinning next to a wall. Tried
  /// at turns 1, 8, 64, 128, … when a body turns by π/2 or more (one GJK on 64 points each).
  /// false: the plain conservative-advancement loop, whose turns depend on the bound alone —
  /// what the bound comparison of bench/ccd measures.
  bool swept_sets = true;
  /// Reuse distances across turns (displacement bound only): DISP is a distance between
  /// configurations, and a body that turns a full turn or more comes back to (nearly) the
  /// configurations of its first turn. A distance d_j certified at time t_j then still bounds
  /// the distance at t from below by d_j − λ_A(t_j, t) − λ_B(t_j, t), with the chord of the
  /// angle actually turned (MotionBound::displacementAt); while that is above the tolerance
  /// and at least a fifth of d_j, the loop steps on it without measuring anything
  /// (CcdResult::reused_steps). Used when a body turns by 1.5π or more over [0, 1]. The
  /// trajectory-length bound cannot recall: the length of the way back only grows.
  bool reuse_distances = true;
  /// Also step by the bodies' motion relative to each other (both bounds): how fast B moves
  /// as seen from A (or A from B), from the difference of their rotation vectors and the
  /// velocity of one centre in the other's frame — a trajectory-length bound of the relative
  /// motion. It is 0 for two bodies on the same motion (their distance cannot change) and
  /// small for nearly the same motion (a part riding a carrier, a stack moved by an
  /// integrator), where λ_A + λ_B would make the loop creep at steps of the gap's worth of
  /// both motions. Each step is the longer of the two; for independent motions the relative
  /// bound is seldom the smaller and is then not evaluated. false: the bodies' own bounds
  /// alone (what the bound comparison of bench/ccd measures).
  bool relative_motion = true;
  /// Stop at the end of the first period when the configuration repeats: one body static
  /// and the other turning about a world-fixed line (zero velocity: a screw with no
  /// translation, or linear + angular about a fixed centre) by more than a full turn. Its
  /// pose then repeats every 2π/|ω| of τ, so a proof over one period proves [0, 1] free, and
  /// a first contact lies in the first period: a spin of any number of turns costs one turn
  /// (CcdResult::period). Both bounds. false: the loop walks through every turn (what the
  /// bound comparison of bench/ccd measures).
  bool periodicity = true;
  /// Near contact with a mesh (the other body a mesh or a primitive), also step by the
  /// separating slabs of the near triangle pairs (or of each near triangle and the
  /// primitive): each closes only as fast as the bodies move along its own normal (and turn
  /// across it), so a body sliding or spinning just above a non-convex surface — resting
  /// contact in a dynamics engine, a box or a part gliding over terrain — takes steps of the
  /// motion along the surface's normal rather than of its whole speed. Triangles further
  /// apart than the bodies can move in the step are pruned on the meshes' bounding-volume
  /// trees.
  /// Both bounds. false: the plain steps (what the bound comparison of bench/ccd measures).
  bool triangle_slabs = true;
};

/// The answer of a CCD query (the JSON of `cdist ccd`).
struct CcdResult {
  bool collides = false;  ///< true for Contact, InitialContact and Unresolved
  /// Time of first contact (Contact, InitialContact: 0) or the last safe time (Unresolved);
  /// NaN when Free.
  double toc = 0.0;
  CcdStatus status = CcdStatus::Free;
  int iterations = 0;      ///< loop turns that evaluated a distance bound
  /// Steps taken on a recalled distance of an earlier turn (CcdOptions::reuse_distances),
  /// which evaluate no distance; iterations + reused_steps is bounded by max_iterations.
  int reused_steps = 0;
  int distance_calls = 0;  ///< exact (BVH / GJK) distance evaluations
  /// Convex-hull evaluations (second cascade level): a lower bound, and for two convex
  /// bodies (primitives or closed convex meshes) their distance to GJK's 0.1 %.
  int hull_calls = 0;
  /// Convex-cover evaluations (third level, for a non-convex mesh whose hull is too close to
  /// the other body): the distance of convex parts that together contain the mesh, a lower
  /// bound that spares the exact distance while the parts are well apart.
  int cover_calls = 0;
  /// Swept-set certificates tried (CcdOptions::swept_sets): one GJK on 64 points each.
  int swept_checks = 0;
  /// Steps (loop turns or reused steps) that the relative-motion bound made longer than the
  /// bodies' own bounds allowed (CcdOptions::relative_motion).
  int relative_steps = 0;
  /// Steps that the near triangle pairs' slabs made longer than the distance alone allowed
  /// (CcdOptions::triangle_slabs).
  int triangle_slab_steps = 0;
  /// The period of the bodies' configuration (in τ) when it repeats within [0, 1]
  /// (CcdOptions::periodicity): the loop checked [0, period] only, the rest repeating it.
  /// 0 when the configuration does not repeat or periodicity is off.
  double period = 0.0;
  /// Closest points of A and B (world): at toc for Contact and InitialContact; otherwise
  /// those of the smallest distance computed during the query (for a query settled by the
  /// bounding balls alone, the balls' centres).
  Vec3 point_a = Vec3::Zero();
  Vec3 point_b = Vec3::Zero();
  /// Unit vector from point_a towards point_b. When they coincide (touching or overlapping;
  /// also within 1e-13 of their coordinates, where the direction would be rounding noise):
  /// for inflated shapes (sphere, capsule) whose cores are apart, the direction from A's
  /// core (centre point or segment) to B's, else from A's bounding centre to B's; zero if
  /// that is undefined as well.
  Vec3 normal = Vec3::Zero();
  double seconds = 0.0;  ///< wall-clock time of the query
};

/// What one query of a pair can hand to the next query of the same pair — a dynamics
/// engine's next step, a planner's next edge — so that its first turns start where the last
/// query ended: GJK's last simplex and support vertices on the two hulls, and the closest
/// triangles of the last exact mesh distance. It only changes where the searches start: every
/// bound is recomputed and certified at the new poses, so an answer is as certain as without
/// it (GJK may stop at a slightly different slab, so the steps, a toc, or the status of a near
/// miss within the tolerance can differ — both answers are right). Default-constructed:
/// nothing known.
/// One per pair (and thread); one from another pair is safe — indices are range-checked —
/// but wasted. The fields are the loop's own state, not for editing.
struct CcdWarmStart {
  std::uint32_t support_a = 0, support_b = 0;   ///< support vertices (hull vertex indices)
  int simplex_size = 0;                          ///< 0 … 4
  std::uint32_t simplex_a[4] = {0, 0, 0, 0};     ///< GJK simplex: hull vertex indices of A
  std::uint32_t simplex_b[4] = {0, 0, 0, 0};     ///< … and of B
  int triangle_a = -1, triangle_b = -1;          ///< closest triangles of the last exact distance
};

/// The distance between two placed bodies.
struct Separation {
  double lower = 0.0;   ///< a certified lower bound on the true distance (≥ 0)
  /// The computed distance, an upper bound of the true one (within rounding), that of the
  /// witness points: 0 where the bodies are found touching (for two primitives FCL's
  /// collision test takes pairs within about 1e-6 for touching). Where FCL's GJK and its
  /// collision tests disagree on two primitives, the bounds come from the bodies' hulls (for
  /// a cylinder its circumscribed prism: upper then exceeds the distance by up to 0.12 % of
  /// the radius).
  double upper = 0.0;
  Vec3 point_a = Vec3::Zero();  ///< witness point on A (world)
  Vec3 point_b = Vec3::Zero();  ///< witness point on B (world)
};

/// Continuous collision checker for one pair of bodies. Build once per pair (this selects
/// the distance path and caches everything), then query as often as needed: queries are
/// const, thread-safe and do not allocate in cdist's code (FCL's GJK path may) once the
/// calling thread has made one. The swept-set check and the triangle slabs keep scratch
/// buffers per thread (about 2 KB), sized by the thread's first query that uses them and
/// grown when a deeper traversal needs more; a dynamics engine's own threads pay this once.
/// A batch call starts its worker threads anew on each call, so those allocate again.
class CcdChecker {
 public:
  /// @param[in] a, b the two bodies (shared, not copied)
  CcdChecker(Body a, Body b);

  /// Conservative advancement of A moving by `motion_a` and B by `motion_b` over [0, 1].
  /// @throws Error InvalidArgument for tolerance ≤ 0 or not finite, max_iterations < 1, or
  ///         a tolerance not above 4 × distanceMargin() of this scene (checked where the loop
  ///         first needs an exact distance: a query that never comes near contact does not
  ///         look at the margin, so a scene far from the origin may pass one query and not the next).
  CcdResult query(const Motion& motion_a, const Motion& motion_b, const CcdOptions& options = {}) const;
  /// The same, starting from (and updating) `warm`, the state the previous query of this
  /// pair ended with (see CcdWarmStart).
  CcdResult query(const Motion& motion_a, const Motion& motion_b, const CcdOptions& options, CcdWarmStart& warm) const;

  /// The exact distance of A at pose qa and B at pose qb, with its certified lower bound.
  /// @throws Error NonFiniteValue if a pose holds a NaN or infinite number (also distanceMargin).
  Separation separation(const Pose& qa, const Pose& qb) const;

  /// The safety margin subtracted from a computed distance of the bodies at these poses to
  /// make it a lower bound: 1e-10 × E_pair + 1e-13 × E.
  /// - E_pair = ‖t_B − t_A‖ + the bodies' bounding-ball centres' norms and radii: the pair's
  ///   size in the frame where every exact distance is computed (A's, or the mesh's), whatever
  ///   the scene's distance from the origin (rounding of the closed-form distances).
  /// - E = ‖t_A‖ + ‖t_B‖ + the same centres and radii: the world coordinates' size (placing
  ///   points, and the bounding-ball and hull levels, which compute in world coordinates;
  ///   450 ulps of it). 10⁶ from the origin this part is 2e-7.
  /// Where FCL's GJK measures (mesh–cylinder triangles, primitive pairs) the lower bound is a
  /// support-function gap along GJK's direction instead, certified whatever GJK's accuracy. A
  /// query adds, all along its motions, 1e-13 × (|c| + |v|) of each rotating motion, 1e-13 ×
  /// |v| of a translating one (Motion::poseAt's rounding). See docs/ccd.md, "Distance margin".
  double distanceMargin(const Pose& qa, const Pose& qb) const;

  /// The bodies.
  const Body& a() const;
  const Body& b() const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

/// One query of a batch.
struct CcdQuery {
  Motion a;  ///< motion of body A
  Motion b;  ///< motion of body B
};

/// Runs many queries of one pair of bodies on up to `threads` threads (0: the hardware's
/// concurrency), the calling thread among them. out[i] is the result of queries[i]; equal to
/// calling query() one by one. Other threads are started only when the batch is worth it:
/// the calling thread begins alone and starts them once the queries left are estimated to
/// take longer than about 0.25 ms (starting a thread costs 30–100 µs), so a handful of cheap
/// queries — a physics step's few pairs — runs at the cost of a plain loop. Every query runs,
/// also when another one throws (e.g. the tolerance is too small for one pair far from the
/// origin): out[i] holds the result of every query that did not throw, and then the error of
/// the lowest-index query that threw is rethrown — an Error of the same code whose message
/// starts "query i: " (another exception type as it is).
void ccdBatch(const CcdChecker& checker, const CcdQuery* queries, std::size_t count, CcdResult* out,
              const CcdOptions& options = {}, unsigned threads = 0);

/// Runs queries of many pairs as above: out[i] = checkers[i]->query(queries[i].a,
/// queries[i].b, options). A null checkers[i] is that query's error (InvalidArgument).
void ccdBatch(const CcdChecker* const* checkers, const CcdQuery* queries, std::size_t count, CcdResult* out,
              const CcdOptions& options = {}, unsigned threads = 0);

/// A dynamics engine's step over many pairs, each with the warm start it keeps between steps:
/// out[i] = checkers[i]->query(queries[i].a, queries[i].b, options, warm[i]). The warm[i] must
/// be distinct objects (each is written by the thread that runs query i).
void ccdBatch(const CcdChecker* const* checkers, const CcdQuery* queries, std::size_t count, CcdResult* out,
              CcdWarmStart* warm, const CcdOptions& options = {}, unsigned threads = 0);

}  // namespace cdist::ccd
