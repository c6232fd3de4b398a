// The conservative-advancement loop (ccd.hpp, ARCHITECTURE.md) and the batch calls.
#include <cdist/ccd/ccd.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <string>

#include "body_impl.hpp"
#include "deadline.hpp"
#include "distance.hpp"
#include "distance_recall.hpp"
#include "hull_gap.hpp"
#include "parallel_for.hpp"
#include "periodic_motion.hpp"
#include "relative_bound.hpp"
#include "slab_bound.hpp"
#include "swept_core.hpp"
#include "triangle_slabs.hpp"
#include "warm_start.hpp"

namespace cdist::ccd {

namespace {
constexpr double kPi = 3.14159265358979323846;
// The hull slab steps alone when it is at least this share of a real distance of two points
// of the bodies (then a step is at least about that share of the step an exact distance would
// allow, at a fraction of its cost). The cover's share is detail::kCoverShare.
constexpr double kHullShare = 0.5;
// A recalled distance (distance_recall.hpp) steps alone while it is at least this share of
// the distance it was recalled from (near the configuration where that one was measured, a
// new measurement would not give much more; a recalled step costs a few sines). 0.5 leaves
// 1.6× more evaluations on ccd_bench's free spins of 4π and more, 0.0 no fewer than 0.2.
constexpr double kRecallShare = 0.2;
}  // namespace

const char* toString(CcdStatus status) noexcept {
  switch (status) {
    case CcdStatus::Free: return "free";
    case CcdStatus::Contact: return "contact";
    case CcdStatus::Unresolved: return "unresolved";
    case CcdStatus::InitialContact: return "initial_contact";
  }
  return "unknown";
}

struct CcdChecker::Impl {
  Body a, b;
  detail::PairDistance distance;
  Impl(Body a_in, Body b_in) : a(std::move(a_in)), b(std::move(b_in)), distance(a, b) {}
};

CcdChecker::CcdChecker(Body a, Body b) : impl_(std::make_shared<Impl>(std::move(a), std::move(b))) {}

const Body& CcdChecker::a() const { return impl_->a; }
const Body& CcdChecker::b() const { return impl_->b; }

// The poses go to FCL, which asserts (aborts) or answers NaN on non-finite numbers.
Separation CcdChecker::separation(const Pose& qa, const Pose& qb) const {
  requireFinitePose(qa, "pose of A");
  requireFinitePose(qb, "pose of B");
  return impl_->distance(qa, qb, true);
}

double CcdChecker::distanceMargin(const Pose& qa, const Pose& qb) const {
  requireFinitePose(qa, "pose of A");
  requireFinitePose(qb, "pose of B");
  return impl_->distance.margin(qa, qb);
}

namespace {

// The witness points and the normal (ccd.hpp): from pa to pb; where they coincide — also
// to rounding, when the sign of pb − pa would be noise — along `core` (from A's core to B's,
// for inflated shapes that overlap), else from A's bounding centre ca to B's cb.
void setWitness(CcdResult& r, const Vec3& pa, const Vec3& pb, const Vec3& ca, const Vec3& cb,
                const Vec3& core = Vec3::Zero()) {
  r.point_a = pa;
  r.point_b = pb;
  const double noise = 1e-13 * (pa.stableNorm() + pb.stableNorm());
  Vec3 d = pb - pa;
  if (!(d.stableNorm() > noise)) d = core.stableNorm() > noise ? core : Vec3(cb - ca);
  const double n = d.stableNorm();
  r.normal = n > 0 ? Vec3(d / n) : Vec3::Zero();
}

}  // namespace

CcdResult CcdChecker::query(const Motion& motion_a, const Motion& motion_b, const CcdOptions& options) const {
  CcdWarmStart cold;
  return query(motion_a, motion_b, options, cold);
}

CcdResult CcdChecker::query(const Motion& motion_a, const Motion& motion_b, const CcdOptions& options,
                            CcdWarmStart& warm) const {
  if (!std::isfinite(options.tolerance) || !(options.tolerance > 0))
    throw Error(ErrorCode::InvalidArgument, "CCD tolerance must be positive and finite, got " +
                                                formatNumber(options.tolerance));
  if (options.max_iterations < 1)
    throw Error(ErrorCode::InvalidArgument, "CCD max_iterations must be at least 1, got " +
                                                std::to_string(options.max_iterations));
  if (!(options.max_seconds > 0))
    throw Error(ErrorCode::InvalidArgument, "CCD max_seconds must be positive (or infinite: no budget), got " +
                                                formatNumber(options.max_seconds));
  const auto start = std::chrono::steady_clock::now();
  const detail::Deadline deadline(start, options.max_seconds);
  const Impl& impl = *impl_;
  const double delta = options.tolerance;
  const MotionBound bound_a = motionBound(impl.a, motion_a);
  const MotionBound bound_b = motionBound(impl.b, motion_b);
  // How fast the bodies move relative to each other (relative_bound.hpp): for two bodies on
  // (nearly) the same motion, far less than their own bounds add up to.
  const detail::RelativeMotionBound relative =
      options.relative_motion ? detail::RelativeMotionBound(impl.a, motion_a, bound_a, impl.b, motion_b, bound_b)
                              : detail::RelativeMotionBound();
  const Vec3& ca = impl.a.boundingCenter();
  const Vec3& cb = impl.b.boundingCenter();
  const double radii = impl.a.boundingRadius() + impl.b.boundingRadius();

  const Body::Impl& ia = impl.a.impl();
  const Body::Impl& ib = impl.b.impl();
  const detail::SlabMotion slab_a(bound_a, motion_a), slab_b(bound_b, motion_b);
  // The largest step over which a slab of gap `gap` along the unit d (from B to A) keeps the
  // bodies δ/2 apart (slab_bound.hpp): never shorter than the unprojected step.
  auto slabStep = [&](const MotionBound& pa, const MotionBound& pb, double gap, double remaining) {
    return maxStep(pa, pb, options.bound, gap - 0.5 * delta, remaining);
  };
  // Whether that slab alone keeps them δ/2 apart up to τ = 1 (no root finding needed).
  auto slabFinishes = [&](const Vec3& d, double gap, double remaining) {
    MotionBound pa, pb;
    detail::slabBounds(slab_a, slab_b, d, pa, pb);
    return pa(options.bound, remaining) + pb(options.bound, remaining) <= gap - 0.5 * delta;
  };
  // The hulls' own decisions (body_impl.hpp: the hull rule).
  const detail::HullRule hull_rule(ia, ib, delta);
  const bool hull_exact = hull_rule.exact;
  bool hulls_apart = false;
  // The swept-set certificate (swept_core.hpp) for rotating bodies: each moving body must
  // rotate (its swept set is then inside a prism about its axis); a static one is its hull.
  // Built when first needed (the bounding balls settle most far pairs at the first turn), and
  // only for turns of a quarter turn or more: below, the plain loop's few steps are cheaper.
  detail::SweptCore swept_a, swept_b;
  bool sweep_test = options.swept_sets && std::max(motion_a.angle(), motion_b.angle()) >= 0.5 * kPi,
       swept_built = false;

  // The rounding of the poses along these motions, beyond the distance margin (distance.hpp).
  const double motion_margin = impl.distance.motionMargin(motion_a, motion_b);
  CcdResult r;
  double best_distance = std::numeric_limits<double>::infinity();
  double t = 0.0;
  // The longer of `step` and the relative-motion step that the certified distance bound
  // `lower` at t allows (each keeps the bodies δ/2 apart on its own).
  auto withRelative = [&](double step, double lower, double remaining) {
    if (!relative.useful() || step >= remaining) return step;
    const double longer = relative.step(t, lower - 0.5 * delta, remaining);
    if (!(longer > step)) return step;
    ++r.relative_steps;
    return longer;
  };
  // Whether the relative-motion bound alone keeps the bodies δ/2 apart up to τ = 1.
  auto relativeFinishes = [&](double lower, double remaining) {
    if (!relative.useful() || relative.step(t, lower - 0.5 * delta, remaining) < remaining) return false;
    ++r.relative_steps;
    return true;
  };
  Vec3 gjk_start = motion_a.start() * ca - motion_b.start() * cb;
  // Where the searches start: the previous turn's state, at the first turn the previous
  // query's (CcdWarmStart), its indices checked against these hulls.
  std::uint32_t hint_a = 0, hint_b = 0;  // support vertices
  detail::GjkSimplex simplex;            // GJK's simplex
  detail::loadWarmStart(warm, ia.hull_points, ib.hull_points, hint_a, hint_b, simplex);
  detail::DistanceHint closest_triangles{warm.triangle_a, warm.triangle_b};  // of the exact distance
  // The cover level serves pairs with a non-convex mesh (covers of several parts) whose hulls
  // do not give their distance. Its vertex pairs are points of the bodies unless a body is a
  // cylinder (whose hull is a circumscribed prism); inflation moves them to the surfaces.
  const bool has_cover = !hull_exact && (ia.cover.partCount() > 1 || ib.cover.partCount() > 1);
  const bool vertices_are_points = ia.kind != ShapeKind::Cylinder && ib.kind != ShapeKind::Cylinder;
  bool have_witness = false;
  Vec3 witness_a = Vec3::Zero(), witness_b = Vec3::Zero();  // last exact closest points, body frames
  // Earlier turns' distances, for a body turning a full turn or more (displacement bound only:
  // the trajectory length of the way back only grows).
  detail::DistanceRecall recall(slab_a, slab_b);
  const bool recalling = options.reuse_distances && options.bound == BoundKind::Displacement && recall.usable();
  // Where the loop may stop: the end of the first period when the pair's configuration
  // repeats (periodic_motion.hpp), else τ = 1. "remaining" below is the time up to it.
  const double horizon = options.periodicity ? detail::periodicHorizon(motion_a, motion_b) : 1.0;
  if (horizon < 1.0) r.period = horizon;
  // The near triangle pairs' slabs (triangle_slabs.hpp), for two meshes or a mesh and a
  // primitive: tried after an exact distance whose step does not finish, when the schedule
  // says it may pay.
  const detail::DistancePath path = impl.distance.path();
  const bool mesh_shape = path == detail::DistancePath::MeshBox || path == detail::DistancePath::MeshRound ||
                          path == detail::DistancePath::MeshCylinder;
  const bool triangle_slabs = options.triangle_slabs && (path == detail::DistancePath::TrianglesFcl || mesh_shape);
  detail::SlabSchedule slab_schedule;
  for (;;) {
    if (r.iterations + r.reused_steps >= options.max_iterations ||
        (r.iterations + r.reused_steps > 0 && deadline.passed())) {
      r.status = CcdStatus::Unresolved;
      r.collides = true;
      r.toc = t;
      break;
    }
    const double remaining = horizon - t;
    // Level zero: a distance of about a turn ago, carried to t (distance_recall.hpp).
    if (recalling) {
      detail::DistanceRecall::Recall plain, slab;
      recall.recall(t, plain, slab);
      auto serves = [&](const detail::DistanceRecall::Recall& old) {
        return old.lower > delta && old.lower >= kRecallShare * old.source;
      };
      if (serves(plain) || serves(slab)) {
        ++r.reused_steps;
        // A slab step is never shorter than the plain step of the same budget.
        double step = 0.0;
        if (serves(slab)) step = slabStep(*slab.slab_a, *slab.slab_b, slab.lower, remaining);
        if (serves(plain) && !(serves(slab) && slab.lower >= plain.lower) && step < remaining)
          step = std::max(step, maxStep(bound_a, bound_b, options.bound, plain.lower - 0.5 * delta, remaining));
        step = withRelative(step, std::max(serves(plain) ? plain.lower : 0.0, serves(slab) ? slab.lower : 0.0), remaining);
        if (step >= remaining) {
          r.status = CcdStatus::Free;
          break;
        }
        if (slab.slab_a) recall.record(t, plain.lower, slab.lower, slab.direction, *slab.slab_a, *slab.slab_b);
        else recall.record(t, plain.lower, slab.lower, slab.direction);
        t += step;
        continue;
      }
    }
    ++r.iterations;
    const Pose qa = motion_a.poseAt(t), qb = motion_b.poseAt(t);
    // Cascade, first level: the bounding balls. If they alone let the loop finish, stop.
    // The balls' gap is a slab gap along the line of centres, so the projected bounds apply.
    const Vec3 wa = qa * ca, wb = qb * cb;
    // Rounding of the placed coordinates is covered by the same margin as the exact distance.
    const double margin = impl.distance.margin(qa, qb) + motion_margin;
    const double centres = (wb - wa).norm();
    const double ball_gap = centres - radii - margin;
    if (ball_gap - 0.5 * delta > 0 &&
        (bound_a(options.bound, remaining) + bound_b(options.bound, remaining) <= ball_gap - 0.5 * delta ||
         (centres > 0 && slabFinishes((wa - wb) / centres, ball_gap, remaining)) ||
         relativeFinishes(ball_gap, remaining))) {
      if (ball_gap < best_distance) {
        best_distance = ball_gap;
        setWitness(r, wa, wb, wa, wb);
      }
      r.status = CcdStatus::Free;
      break;
    }
    // Second level: the hulls' separating slab. It steps alone when far apart (the bound is at
    // least half the distance of a real vertex pair) or when it is the bodies' distance.
    // GJK starts from the previous turn's closest-point direction (the bodies moved little).
    const detail::HullGap hull = detail::hullGap(ia.hull_points, qa, ib.hull_points, qb, gjk_start, hint_a, hint_b, &simplex);
    ++r.hull_calls;
    if ((hull.hull_a - hull.hull_b).squaredNorm() > 0) gjk_start = hull.hull_a - hull.hull_b;
    const double inflation = ia.inflation + ib.inflation;
    const double hull_lower = hull.lower - inflation - margin;
    if (hull_lower > 0) hulls_apart = true;
    const bool hull_is_distance = hull_rule.isDistance(hulls_apart);
    const Vec3 hd = hull.hull_b - hull.hull_a;
    const double hull_len = hd.norm();
    auto hullWitness = [&] {
      // Closest points of the cores' hulls, moved out by the inflation radii to the surfaces.
      // Where the inflated surfaces overlap those would cross (and the normal turn round):
      // both are then the point between them, and the normal runs from A's core to B's.
      // Where the cores' hulls overlap, GJK's points are two arbitrary points inside: both
      // are their midpoint, and the normal runs between the bounding centres.
      Vec3 pa, pb;
      detail::inflatedPoints(hull, ia.inflation, ib.inflation, pa, pb);
      const bool cores_apart = hull.upper > 0;
      if (cores_apart && hull_len >= inflation) return setWitness(r, pa, pb, wa, wb);
      const Vec3 middle = 0.5 * (pa + pb);
      setWitness(r, middle, middle, wa, wb, cores_apart ? hd : Vec3::Zero());
    };
    if (hull_is_distance && hull_rule.contact(hull.upper, inflation, delta)) {
      // GJK's iterate is a pair of real points of the bodies within δ: contact.
      r.status = t == 0.0 ? CcdStatus::InitialContact : CcdStatus::Contact;
      r.collides = true;
      r.toc = t;
      hullWitness();
      break;
    }
    // The step the slab alone allows (0 when it does not separate by more than δ/2).
    // (Its bounds projected on the slab's direction serve the step and the recall log.)
    MotionBound hull_pa, hull_pb;
    if (hull_lower > 0 && (hull_lower > 0.5 * delta || recalling)) detail::slabBounds(slab_a, slab_b, hull.direction, hull_pa, hull_pb);
    const double hull_step = hull_lower > 0.5 * delta ? slabStep(hull_pa, hull_pb, hull_lower, remaining) : 0.0;
    // Logs this turn's certified bound `lower` and the slab, for the recall.
    auto logTurn = [&](double lower) {
      if (recalling) recall.record(t, lower, hull_lower, hull.direction, hull_pa, hull_pb);
    };
    // The slab settles the rest of the interval by itself (free, below): no swept set needed.
    const bool slab_finishes = hull_lower > delta && hull_step >= remaining;
    // The swept sets over the whole rest [t, 1]: apart, they prove the rest free however many
    // turns remain (a body spinning next to a wall). Tried at turns 1, 8, 64, 128, …: a
    // failed try (a hit, or an obstacle within η of the axis) costs one GJK on 64 points.
    const bool sweep_turn = r.iterations == 1 || r.iterations == 8 || r.iterations % 64 == 0;
    if (sweep_test && sweep_turn && !slab_finishes && !swept_built) {
      swept_built = true;
      swept_a = detail::SweptCore(impl.a, motion_a), swept_b = detail::SweptCore(impl.b, motion_b);
      sweep_test = (swept_a.usable() || motion_a.isStatic()) && (swept_b.usable() || motion_b.isStatic());
    }
    // Not tried when the static body's closest hull point is within reach of the cylinder the
    // other body fills: the swept set cannot be apart from it then (a hit coming up).
    auto withinReach = [&] {
      return (motion_b.isStatic() && swept_a.usable() &&
              swept_a.reachDistance(t, hull.hull_b) - ib.inflation <= 0.5 * delta + 2 * margin) ||
             (motion_a.isStatic() && swept_b.usable() &&
              swept_b.reachDistance(t, hull.hull_a) - ia.inflation <= 0.5 * delta + 2 * margin);
    };
    if (sweep_test && sweep_turn && !slab_finishes && !withinReach()) {
      thread_local detail::SupportPoints core_a, core_b;
      const detail::SupportPoints* pa = &ia.hull_points;
      const detail::SupportPoints* pb = &ib.hull_points;
      Pose pose_a = qa, pose_b = qb;
      // A static body is its hull ⊕ ball(inflation); a swept set is its polytope itself.
      double radius_a = ia.inflation, radius_b = ib.inflation;
      if (swept_a.usable()) pa = &core_a, pose_a = Pose::Identity(), radius_a = 0.0;
      if (swept_b.usable()) pb = &core_b, pose_b = Pose::Identity(), radius_b = 0.0;
      // Rounding: the margin of these poses, twice, and of the cores' reach (c + v).
      const double rounding =
          2 * margin + 1e-10 * (motion_a.velocity().stableNorm() + motion_b.velocity().stableNorm() + radius_a + radius_b);
      // Two tries: the K-gons as built, then each turned to face the other body, where the
      // polytope is exactly as far out as the cylinder (swept_core.hpp). The second proves a
      // needle or plate spinning over a floor closer than the K-gon's 2 % of η excess.
      // It faces along the closest pair of the axis's parallelogram and the other body (its
      // hull, or its own parallelogram if it turns too): a direction, not the other body's
      // nearest point, since on a face (a floor) that point is anywhere under the body, and the
      // direction from the axis to it was as slanted as chance made it.
      bool proved = false;
      Vec3 a_to_b = Vec3::Zero();
      for (int attempt = 0; attempt < 2 && !proved; ++attempt) {
        if (attempt == 1) {
          thread_local detail::SupportPoints axis_a, axis_b;
          if (swept_a.usable()) swept_a.axisCorners(t, axis_a);
          if (swept_b.usable()) swept_b.axisCorners(t, axis_b);
          std::uint32_t ha = 0, hb = 0;
          // (A static body's hull is placed by pose_a or pose_b as above; the axes are in world
          // coordinates, as the K-gons, at the identity those poses then are.)
          const detail::HullGap axes = detail::hullGap(swept_a.usable() ? axis_a : *pa, pose_a, swept_b.usable() ? axis_b : *pb,
                                                       pose_b, hull.hull_a - hull.hull_b, ha, hb);
          if (axes.upper > 0) a_to_b = axes.hull_b - axes.hull_a;
        }
        const Vec3 b_to_a = -a_to_b;
        if (swept_a.usable()) swept_a.corners(t, core_a, attempt == 0 ? nullptr : &a_to_b);
        if (swept_b.usable()) swept_b.corners(t, core_b, attempt == 0 ? nullptr : &b_to_a);
        std::uint32_t ha = 0, hb = 0;
        const detail::HullGap swept = detail::hullGap(*pa, pose_a, *pb, pose_b, hull.hull_a - hull.hull_b, ha, hb);
        ++r.swept_checks;
        proved = swept.lower - radius_a - radius_b - rounding > 0.5 * delta;
      }
      if (proved) {
        if (hull_len - inflation < best_distance) {  // the closest pair seen: this turn's hulls
          best_distance = hull_len - inflation;
          hullWitness();
        }
        r.status = CcdStatus::Free;
        break;
      }
    }
    // Use the slab's step alone when it settles the rest of the interval (free, whatever the
    // exact distance would say), when it is at least half of a real distance — that of the
    // support vertex of one body to the other body —, or when it is the distance (see
    // hull_is_distance).
    // Only above δ: every step then has a budget ≥ δ/2, so the loop cannot stall short of δ.
    bool use_hull = hull_lower > delta && (hull_is_distance || slab_finishes);
    if (hull_lower > delta && !use_hull) {
      // (A cylinder's support vertices are corners of its circumscribed prism, not its points.)
      double upper = std::numeric_limits<double>::infinity();
      if (ia.kind != ShapeKind::Cylinder) upper = detail::pointToBody(ib, qb, hull.point_a) - ia.inflation;
      if (!(hull_lower >= kHullShare * upper) && ib.kind != ShapeKind::Cylinder)
        upper = std::min(upper, detail::pointToBody(ia, qa, hull.point_b) - ib.inflation);
      use_hull = hull_lower >= kHullShare * upper;
    }
    if (use_hull) {
      if (hull_len - inflation < best_distance) {
        best_distance = hull_len - inflation;
        hullWitness();
      }
      const double step = withRelative(hull_step, std::max(hull_lower, ball_gap), remaining);
      if (step >= remaining) {
        r.status = CcdStatus::Free;
        break;
      }
      logTurn(std::max(hull_lower, ball_gap));
      t += step;
      continue;
    }
    // Third level, for a non-convex mesh: its convex cover (convex_cover.hpp). It steps alone
    // under the same rule as the slab, the real distance being the last exact distance's
    // closest points moved with the bodies, or the closest vertex pair the cover met.
    double cover_lower = 0.0;
    if (has_cover) {
      const double upper = have_witness ? (qb * witness_b - qa * witness_a).norm()
                                        : std::numeric_limits<double>::infinity();
      const detail::CoverTurn cover = detail::coverTurn(ia, qa, ib, qb, delta, upper, margin);
      ++r.cover_calls;
      cover_lower = cover.lower;
      if (cover.gap.complete && vertices_are_points && inflation == 0 && cover.gap.vertex_pair < best_distance) {
        best_distance = cover.gap.vertex_pair;
        setWitness(r, cover.gap.point_a, cover.gap.point_b, wa, wb);
      }
      if (cover.steps) {
        const double lower = std::max({cover_lower, ball_gap, hull_lower});
        const double step = withRelative(
            std::max(hull_step, maxStep(bound_a, bound_b, options.bound, lower - 0.5 * delta, remaining)), lower, remaining);
        if (step >= remaining) {
          r.status = CcdStatus::Free;
          break;
        }
        logTurn(lower);
        t += step;
        continue;
      }
    }
    // Fourth level: the exact distance with its certified lower bound.
    if (!(margin < 0.25 * delta)) throw detail::toleranceTooSmall("CCD", "CcdOptions", delta, margin);
    const Separation s = impl.distance(qa, qb, t == 0.0, &closest_triangles);
    ++r.distance_calls;
    if (s.upper <= delta) {
      r.status = t == 0.0 ? CcdStatus::InitialContact : CcdStatus::Contact;
      r.collides = true;
      r.toc = t;
      setWitness(r, s.point_a, s.point_b, wa, wb);
      break;
    }
    if (s.upper < best_distance) {
      best_distance = s.upper;
      setWitness(r, s.point_a, s.point_b, wa, wb);
    }
    witness_a = qa.inverse(Eigen::Isometry) * s.point_a;
    witness_b = qb.inverse(Eigen::Isometry) * s.point_b;
    have_witness = true;
    // Every point of the step keeps the bodies at least δ/2 apart.
    const double lower = std::max({s.lower - motion_margin, ball_gap, hull_lower, cover_lower});
    double step = withRelative(
        std::max(hull_step, maxStep(bound_a, bound_b, options.bound, lower - 0.5 * delta, remaining)), lower, remaining);
    if (triangle_slabs && step > 0 && step < remaining &&
        slab_schedule.tryNow(slab_a, slab_b, options.bound, s.point_a, s.point_b, lower - 0.5 * delta, step, remaining)) {
      detail::TriangleSlabQuery query;
      query.bound_a = &bound_a, query.bound_b = &bound_b, query.slab_a = &slab_a, query.slab_b = &slab_b;
      query.kind = options.bound, query.delta = delta, query.margin = margin;
      query.floor = step, query.target = slab_schedule.target(step, remaining);
      query.max_leaf_pairs = detail::SlabSchedule::kPairs;
      const bool mesh_is_a = ia.kind == ShapeKind::Mesh;
      const detail::TriangleSlabStep slabs =
          !mesh_shape ? detail::triangleSlabStep(*ia.triangles, qa, *ib.triangles, qb, query)
          : mesh_is_a ? detail::triangleShapeSlabStep(*ia.triangles, qa, ib, qb, true, query)
                      : detail::triangleShapeSlabStep(*ib.triangles, qb, ia, qa, false, query);
      slab_schedule.record(query, slabs);
      if (slabs.improved) {
        step = slabs.step;
        ++r.triangle_slab_steps;
      }
    }
    if (step >= remaining) {
      r.status = CcdStatus::Free;
      break;
    }
    if (!(step > 0)) {
      // Neither a gap above δ/2 nor a contact within δ is certified here: the exact distance
      // could not decide (FCL's GJK finding an overlap its collision test denies, a thin
      // cylinder 1e-5 into a box). No step can be taken, and the same turn again would decide
      // nothing: stop now (a possible collision at t) instead of spending the whole budget.
      r.status = CcdStatus::Unresolved;
      r.collides = true;
      r.toc = t;
      break;
    }
    logTurn(lower);
    t += step;
  }
  detail::saveWarmStart(hint_a, hint_b, simplex, warm);
  warm.triangle_a = closest_triangles.triangle_a, warm.triangle_b = closest_triangles.triangle_b;
  if (r.status == CcdStatus::Free) {
    r.collides = false;
    r.toc = std::numeric_limits<double>::quiet_NaN();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {

// Runs out[i] = query(i) for every i, each query even if another threw (an engine's step keeps
// the answers of its other pairs); then rethrows the error of the lowest-index query that
// threw, a cdist Error naming it ("query 7: …", same code).
template <class Query>
void runBatch(std::size_t count, unsigned threads, CcdResult* out, const Query& query) {
  std::mutex failure;  // taken only when a query throws
  std::size_t failed = count;
  std::exception_ptr error;
  detail::parallelFor(count, threads, [&](std::size_t i) {
    try {
      out[i] = query(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure);
      if (i < failed) failed = i, error = std::current_exception();
    }
  });
  if (!error) return;
  try {
    std::rethrow_exception(error);
  } catch (const Error& e) {
    throw Error(e.code(), "query " + std::to_string(failed) + ": " + e.what());
  }
}

// checkers[i], or an error for a null entry (that query's error, like any other).
const CcdChecker& checkerAt(const CcdChecker* const* checkers, std::size_t i) {
  if (checkers[i] == nullptr) throw Error(ErrorCode::InvalidArgument, "the checker is null");
  return *checkers[i];
}

}  // namespace

void ccdBatch(const CcdChecker& checker, const CcdQuery* queries, std::size_t count, CcdResult* out,
              const CcdOptions& options, unsigned threads) {
  runBatch(count, threads, out, [&](std::size_t i) { return checker.query(queries[i].a, queries[i].b, options); });
}

void ccdBatch(const CcdChecker* const* checkers, const CcdQuery* queries, std::size_t count, CcdResult* out,
              const CcdOptions& options, unsigned threads) {
  runBatch(count, threads, out,
           [&](std::size_t i) { return checkerAt(checkers, i).query(queries[i].a, queries[i].b, options); });
}

void ccdBatch(const CcdChecker* const* checkers, const CcdQuery* queries, std::size_t count, CcdResult* out,
              CcdWarmStart* warm, const CcdOptions& options, unsigned threads) {
  runBatch(count, threads, out,
           [&](std::size_t i) { return checkerAt(checkers, i).query(queries[i].a, queries[i].b, options, warm[i]); });
}

}  // namespace cdist::ccd
