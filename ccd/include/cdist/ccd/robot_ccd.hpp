#pragma once
/// @file robot_ccd.hpp
/// Certified continuous collision detection of a robot moving along a straight segment in
/// joint space, q(τ) = q0 + τ (q1 − q0), τ ∈ [0, 1] — a planner's roadmap edge — against a
/// static environment, and optionally against itself.
///
/// Method: conservative advancement (cdist/ccd/ccd.hpp) for every pair of a link's collision
/// element and an obstacle, and (self-collision) of two elements of a checked link pair. Each
/// pair is certified up to its own time t:
///
///     s ← a certified lower bound on the pair's distance at q(t)
///     if the computed distance is ≤ δ: contact at t
///     Δ ← the largest step with  B_k(t, Δ) ≤ s − δ/2       (two links: B_a + B_b ≤ s − δ/2,
///                                                            without the joints both share)
///     t ← t + Δ, until t reaches the end (1, or the earliest contact found so far)
///
/// where B_k is the joint-space bound of cdist/robot/joint_bound.hpp: the chord form,
/// Σ_j 2 sin(min(|Δq_j|, π)/2) η_jk (+ |Δq_j| for prismatic joints), or
/// as an option the trajectory-length form Σ_j |Δq_j| η_jk, with η_jk recomputed at q(t) each
/// turn. Both bound the displacement of every point of link k over the whole sub-interval, so
/// every interval a loop steps over keeps the pair at least δ/2 apart. For two links the
/// joints on both paths from the base are left out of B_a + B_b: they move the pair as one
/// rigid body, which does not change its distance. A pair near one obstacle does not hold
/// back the pairs of other obstacles or links: each steps on its own certificate. The pairs
/// of one link element and its obstacles share the turns of one loop, and so do the element
/// pairs of one self-collision link pair: the link's (pair's) bound is prepared once per turn
/// (the cost of a turn) and each pair is evaluated again once it has used three quarters of
/// its certificate; every step stays within every pair's.
///
/// The lower bound s of a turn is the cheapest that serves, in this order (as in ccd.hpp):
/// 1. the bounding balls, when they stay apart over the whole rest of the segment (B_k over
///    the rest ≤ their gap − δ/2): the pair is settled — links far from the environment cost
///    no distance call at all. At τ = 0 this runs once per link, not once per pair: the link is
///    placed and bounded over the whole segment once, and each obstacle costs a test of its
///    ball (most far ones without even their pair's rounding margin), so many obstacles are
///    cheap (UR5, short edges among 10,000 boxes: 0.26 ms; docs/robot_benchmarks.md). The
///    self-collision pairs get their first ball test from one preparation of every link at
///    τ = 0 (a 48-link chain's 1,081 pairs: 0.54 ms per short edge), and the element pairs of
///    one link pair that it leaves share one loop's turns;
/// 2. the separating slab of the convex hulls: GJK on the hull vertices (warm-started from the
///    pair's previous turn) chooses the direction, and the bound is the exact support values
///    along it minus the inflation radii and the rounding margin, so it holds however GJK
///    converges. It serves when it exceeds δ and is at least a fifth of a real distance of two
///    body points (the last closest points moved with the bodies, or a support vertex's
///    distance to the other body): a turn on it costs a few µs, an exact distance tens, so
///    several shorter steps are cheaper than one exact one — near a grazing contact the link's
///    extreme part lies on its hull and this bound carries the approach. When both bodies
///    are convex (box, sphere, capsule, or a mesh recognised as a closed convex surface,
///    Body::isClosedConvexMesh) the hulls' distance is the pair's distance: GJK's iterate then
///    decides contact and the slab carries every step, with no exact distance at all;
/// 3. for a non-convex link mesh, the distance of its convex parts (hulls of groups of
///    neighbouring triangles, built with the link's Body) to the other body's parts, under the
///    same rule; two neighbouring links whose hulls overlap are usually apart part by part;
/// 4. the exact distance of the rigid layer (the FCL path of CcdChecker::separation, its test
///    for a mesh inside a solid box at τ = 0 only: later the surfaces would have had to come
///    within δ/2 first) and its certified lower bound; its closest points feed the next turn's
///    share test.
///
/// Guarantees (the same as the rigid CcdChecker, ccd.hpp):
/// - `Free` proves that no checked link touches any obstacle (or checked link) on [0, 1];
/// - `Contact`: toc is never later than the true first contact, and at toc the reported link
///   is within δ of the reported obstacle (or other link);
/// - `InitialContact`: within δ at τ = 0;
/// - `Unresolved`: a loop spent its iteration budget, or could not certify the distance above
///   δ/2 although the computed distance exceeds δ (the rigid layer's lower bound is loose,
///   which only its GJK paths allow): that pair is unresolved at once, without spinning;
///   collides is true and toc is the last time proven safe.
///
/// Once a contact is found at time T, the remaining loops only have to reach T.
///
/// Geometry: each collision element of a link (cdist::robot::CollisionShape) becomes one
/// cdist::ccd::Body — a mesh as its triangle soup, a box, cylinder or sphere as FCL's solid
/// primitive. The bound B_k uses the link's point model (robot_model.hpp), which contains
/// every element (the cylinder and sphere polytopes circumscribe the solids), so it bounds
/// the motion of every point of every element.
///
/// Joint limits: the checked query rejects joint vectors outside the URDF limits by default
/// (RobotModel::checkJointLimits; the segment between two vectors within the limits stays
/// within them); RobotCcdOptions::check_limits = false accepts them, and the motion is then
/// the straight segment all the same. Continuous, planar and floating joints have no limits.
/// A floating joint's quaternion must not pass through zero on the segment (q0's and q1's
/// quaternions antiparallel): that is rejected as well.

#include <cdist/ccd/body.hpp>
#include <cdist/ccd/ccd.hpp>
#include <cdist/robot/joint_bound.hpp>
#include <cdist/robot/robot_disp.hpp>
#include <cdist/robot/srdf.hpp>

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cdist::ccd {

/// One static obstacle: a body at a fixed pose in the robot's base frame.
struct Obstacle {
  Body body;                     ///< its shape (body coordinates)
  Pose pose = Pose::Identity();  ///< body → base frame
  std::string name;              ///< how messages and results name it ("b", "obstacles[2]", a file name)
};

/// Settings of one robot CCD query.
struct RobotCcdOptions {
  robot::BoundForm bound = robot::BoundForm::Chord;  ///< the chord bound or the trajectory length
  double tolerance = 1e-4;     ///< δ > 0: contact once a distance is ≤ δ (base-frame units)
  int max_iterations = 10000;  ///< ≥ 1: loop turns per (element, obstacle) or (element, element) pair before "unresolved"
  bool check_limits = true;    ///< checked query: reject joint vectors outside the URDF limits
  /// > 0: a time budget for one query, in seconds of the steady clock (+∞: none). Once the
  /// query has run this long, a pair that is due for a turn after its first ends the query
  /// "unresolved" at the last time all pairs had certified (never a false "free"), as when its
  /// turns run out. Every pair still gets its first turn (a contact at τ = 0 is always found),
  /// so a query overruns it by up to one turn of every pair not settled when it runs out
  /// (of a 48-link chain's 1,128 self pairs: 4.4 ms on a budget of 1e-9 s).
  double max_seconds = std::numeric_limits<double>::infinity();
};

/// A static environment and the loop settings a scene file may carry.
struct Environment {
  std::vector<Obstacle> obstacles;       ///< may be empty (then only self-collision is checked)
  std::optional<double> tolerance;       ///< the scene's "tolerance", when it has one
  std::optional<int> max_iterations;     ///< the scene's "max_iterations", when it has one

  /// `base` with the scene's tolerance and budget where it gives them, as `cdist ccd-robot`
  /// runs it: `ccd.query(q0, q1, env.options())`.
  RobotCcdOptions options(RobotCcdOptions base = {}) const {
    base.tolerance = tolerance.value_or(base.tolerance);
    base.max_iterations = max_iterations.value_or(base.max_iterations);
    return base;
  }
};

/// Reads an environment file:
/// - `*.json`: a scene file (FORMATS.md) whose body "b" and the bodies of the optional array
///   "obstacles" are the obstacles, in the robot's base frame at their "pose". Body "a" is
///   ignored (if present it is still read and must be valid) and may be omitted (so may "b"
///   when "obstacles" is given); "b" must not move.
/// - anything else: one mesh file (loadMesh), one obstacle at the identity pose.
/// @throws Error FileNotFound, UnreadableFile, InvalidArgument (naming the file and key, e.g. a
///         scene without any obstacle, or a moving "b"), and the mesh loader's errors.
Environment loadEnvironment(const std::string& path);

/// Which pairs of links are checked against each other (self-collision).
struct SelfCollisionSetup {
  bool enabled = false;  ///< check self-collision at all
  /// Skip adjacent links: a link and its nearest ancestor with geometry (links without
  /// geometry in between are looked through). Links that no moving joint separates (fixed
  /// joints only) are always skipped: they never move relative to each other.
  bool skip_adjacent = true;
  /// Further pairs (link names) to skip, e.g. links that touch by design.
  std::vector<std::pair<std::string, std::string>> skip;
  /// Pairs (link names) to check even when adjacent (overrides skip_adjacent, not `skip`).
  std::vector<std::pair<std::string, std::string>> check;
};

/// The answer of a robot CCD query (the JSON of `cdist ccd-robot`).
struct RobotCcdResult {
  bool collides = false;               ///< true for Contact, InitialContact and Unresolved
  double toc = 0.0;                    ///< first contact / last safe time; NaN when Free
  CcdStatus status = CcdStatus::Free;  ///< see the file comment
  int iterations = 0;                  ///< loop turns, summed over all pairs
  int distance_calls = 0;              ///< exact distance evaluations (the rigid layer's, as CcdChecker::separation)
  int ball_checks = 0;                 ///< bounding-ball tests that settled a pair for the rest of the segment
  int slab_checks = 0;                 ///< loop turns that stepped on the hulls' slab bound instead of a distance call
  /// Convex-cover evaluations: pairs with a non-convex link mesh whose hulls could not decide,
  /// measured part by part (convex parts that together contain each mesh) before an exact
  /// distance; a turn that steps on them needs no distance call.
  int cover_checks = 0;
  /// The link in contact (index into the model's links()); −1 when Free.
  int link = -1;
  int other_link = -1;  ///< self-collision: the other link; −1 otherwise
  int obstacle = -1;    ///< environment contact: index into environment(); −1 otherwise
  /// Closest points (base frame) on `link` and on the obstacle / other link at toc (Contact,
  /// InitialContact); otherwise (Free, Unresolved) those of the smallest distance computed,
  /// which may be of another pair than the one `link` names.
  Vec3 point_a = Vec3::Zero();
  Vec3 point_b = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  ///< unit vector from point_a to point_b (zero if undefined)
  double seconds = 0.0;        ///< wall-clock time of the query
};

/// One collision element of a link as a CCD body.
struct LinkShape {
  Body body;                       ///< the element's geometry (its own frame)
  Pose origin = Pose::Identity();  ///< the element's frame in the link frame
};

/// A robot and a static environment, preprocessed for CCD queries of joint-space segments.
/// Immutable; const members may be called from many threads at once, each with its own
/// Workspace.
class RobotCcd {
 public:
  /// Builds one CCD body per collision element of every link, and the checkers of every
  /// (element, obstacle) pair and of the self-collision pairs.
  /// @param[in] model        the robot; every link with collision points must have shapes
  ///                         (robot_model.hpp: the URDF reader fills them)
  /// @param[in] environment  static obstacles in the robot's base frame
  /// @param[in] self         which link pairs are checked against each other
  /// @throws Error InvalidModel (no link with collision geometry, a link with points but no
  ///         shapes, a mesh element without triangles), InvalidArgument (an unknown link name
  ///         in `self`), naming the link; NonFiniteValue (an obstacle's pose), naming it.
  RobotCcd(robot::RobotModel model, std::vector<Obstacle> environment, const SelfCollisionSetup& self = {});

  /// Per-thread scratch memory (the joint-space bound and its poses) and per-pair search
  /// state: queries do not allocate. Each (element, obstacle) and (element, element) pair
  /// starts its searches where that pair's loop ended in the workspace's previous query
  /// (CcdWarmStart, ccd.hpp): consecutive edges of a path are cheaper, unrelated ones are
  /// not slower. Every answer is certified either way; a contact's toc may differ within the
  /// last δ of the approach from a fresh workspace's. It refers to the RobotDisp of the
  /// RobotCcd that made it: use it only with that RobotCcd, and not after it is destroyed.
  struct Workspace {
    explicit Workspace(const robot::RobotDisp& robot, std::size_t pairs = 0) : bound(robot), warm(pairs) {}
    robot::JointSegmentBound bound;  ///< prepared per loop turn
    std::vector<CcdWarmStart> warm;  ///< per pair (sized by the first query if empty)
  };
  /// A workspace for this robot.
  Workspace makeWorkspace() const;

  /// CCD of the segment from q0 to q1, without checking the joint vectors (nor rescaling a
  /// floating joint's quaternions, which should then have lengths within about 1e±100).
  /// @param[in] q0, q1  model().jointVectorSize() values each
  /// @param[in,out] ws  from makeWorkspace() (or built on robotDisp())
  /// @throws Error InvalidArgument for a bad tolerance or budget (as CcdChecker::query), or a
  ///         workspace made for another robot.
  RobotCcdResult query(const double* q0, const double* q1, Workspace& ws, const RobotCcdOptions& options = {}) const;

  /// CCD of the segment from q0 to q1, checked: lengths and finiteness
  /// (RobotModel::checkJointVector), limits (unless options.check_limits is false), and no
  /// floating quaternion through zero. Allocates a workspace.
  /// @throws Error InvalidArgument / NonFiniteValue naming "q0" or "q1" and the joint.
  RobotCcdResult query(const std::vector<double>& q0, const std::vector<double>& q1,
                       const RobotCcdOptions& options = {}) const;

  /// Checks a segment's ends as the checked query does. @param[in] name0, name1 name them in messages.
  void checkSegment(const std::vector<double>& q0, const std::vector<double>& q1, bool check_limits,
                    const std::string& name0 = "q0", const std::string& name1 = "q1") const;

  /// The robot model.
  const robot::RobotModel& model() const { return robot_->model(); }
  /// The robot preprocessed for DISP (its per-link hulls give the bounds' η).
  const robot::RobotDisp& robotDisp() const { return *robot_; }
  /// The obstacles.
  const std::vector<Obstacle>& environment() const { return environment_; }
  /// The CCD bodies of link k (empty for links without geometry).
  const std::vector<LinkShape>& linkShapes(int link) const { return shapes_[static_cast<std::size_t>(link)]; }
  /// The checked self-collision pairs (link indices, first < second).
  const std::vector<std::pair<int, int>>& selfPairs() const { return self_pairs_; }

  struct Impl;

 private:
  std::shared_ptr<const robot::RobotDisp> robot_;
  std::vector<Obstacle> environment_;
  std::vector<std::vector<LinkShape>> shapes_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::shared_ptr<const Impl> impl_;
};

/// The default self-collision pairs of a model (SelfCollisionSetup's rules), link indices with
/// first < second, over the links that have collision geometry.
/// @throws Error InvalidArgument for an unknown link name in setup.skip / setup.check.
std::vector<std::pair<int, int>> selfCollisionPairs(const robot::RobotModel& model, const SelfCollisionSetup& setup);

/// Adds an SRDF's self-collision entries (cdist/robot/srdf.hpp) to `setup`: every
/// `<disable_collisions>` pair is skipped; a `<disable_default_collisions>` link is skipped
/// against every other link except the pairs an `<enable_collisions>` names; an enabled pair
/// is checked even when adjacent. An explicitly disabled pair stays skipped.
void applySrdf(SelfCollisionSetup& setup, const robot::SrdfCollisions& srdf, const robot::RobotModel& model);

}  // namespace cdist::ccd
