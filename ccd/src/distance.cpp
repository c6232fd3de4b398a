// Distances of placed bodies with certified lower bounds (distance.hpp).
#include "distance.hpp"

#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "body_impl.hpp"
#include "hull_gap.hpp"
#include "mesh_mesh_distance.hpp"
#include "mesh_traversal.hpp"
#include "primitive_support.hpp"

namespace cdist::ccd::detail {

namespace {

// The distance margin has two parts (docs/ccd.md, "Distance margin").
// Every exact distance computes in one body's frame (FCL's OBBRSS traversal and triangle
// distances in A's, cdist's mesh–primitive paths in the mesh's, primitive pairs in A's), where
// the coordinates are of the size of the pair itself (localExtent), wherever the scene is. The
// relative rounding allowance there is kRoundingMargin (about 4.5e5 ulps: far above what the
// closed-form triangle distances and the traversal lose; a stated margin, not a proven one).
constexpr double kRoundingMargin = 1e-10;
// What the world coordinates add: placing points (q · p), the relative pose qa⁻¹ qb, the
// differences and dot products of the ball, hull-slab, cover and swept-set levels, which run
// in world coordinates: each a few roundings of the world coordinates' size (an ulp is 2.2e-16
// of it), so kPlacementMargin = 1e-13 (450 ulps) of the scene's distance from the origin covers
// them with a wide allowance. A scene 10⁶ from the origin has a margin of ~2e-7 from it.
constexpr double kPlacementMargin = 1e-13;
// FCL's GJK (cylinder–triangle, primitive pairs) stops at a distance tolerance: kGjkTolerance
// × E, E the pair's extent in the frame GJK computes in (localExtent: not the scene's distance
// from the origin; for a cylinder–triangle pair, about the cylinder's centre). Its distances
// serve as upper bounds only; the lower bounds are support gaps along its directions
// (shapesFcl, CylinderQuery::leaf), certified whatever its accuracy.
constexpr double kGjkTolerance = 1e-9;

bool isRound(ShapeKind k) { return k == ShapeKind::Sphere || k == ShapeKind::Capsule; }

Separation fromFcl(const fcl::DistanceResult<double>& result, const Pose& qa, const Pose& qb, const Body::Impl& a,
                   const Body::Impl& b) {
  Separation s;
  s.upper = std::max(0.0, result.min_distance);
  s.point_a = result.nearest_points[0];
  s.point_b = result.nearest_points[1];
  if (!s.point_a.allFinite() || !s.point_b.allFinite()) {
    s.point_a = qa * a.bounding_center;
    s.point_b = qb * b.bounding_center;
  }
  return s;
}

}  // namespace

Error toleranceTooSmall(const char* who, const char* options, double delta, double margin) {
  return Error(ErrorCode::InvalidArgument,
               std::string(who) + " tolerance " + formatNumber(delta) +
                   " is too small for this scene: the distance margin (floating-point rounding at these coordinates) is " +
                   formatNumber(margin) + ", and the tolerance (" + options +
                   "::tolerance; `tolerance` of a scene file, --tolerance) must exceed 4 × the margin = " +
                   formatNumber(4 * margin) + " (or smaller coordinates: larger units, or the scene nearer the origin)");
}

double pointToBody(const Body::Impl& body, const Pose& q, const Vec3& point) {
  const Vec3 x = q.inverse() * point;
  switch (body.kind) {
    case ShapeKind::Mesh: {
      RoundQuery query{body.triangles.get(), x, x, false};
      search(query, *body.triangles);
      return std::sqrt(query.best_sq);
    }
    case ShapeKind::Box: return (x.cwiseAbs() - body.half_extents).cwiseMax(0.0).norm();
    case ShapeKind::Sphere: return std::max(0.0, x.norm() - body.radius);
    case ShapeKind::Capsule: {
      const double z = std::clamp(x.z(), -body.half_length, body.half_length);
      return std::max(0.0, (x - Vec3(0, 0, z)).norm() - body.radius);
    }
    case ShapeKind::Cylinder: {
      const double radial = std::max(0.0, std::hypot(x.x(), x.y()) - body.radius);
      const double axial = std::max(0.0, std::abs(x.z()) - body.half_length);
      return std::hypot(radial, axial);
    }
  }
  return 1e300;
}

Vec3 closestPrimitivePoint(const Body::Impl& body, const Pose& q, const Vec3& point) {
  const Vec3 x = q.inverse() * point;
  Vec3 y = x;
  switch (body.kind) {
    case ShapeKind::Mesh: return point;
    case ShapeKind::Box: y = x.cwiseMax(-body.half_extents).cwiseMin(body.half_extents); break;
    case ShapeKind::Sphere: {
      const double r = x.norm();
      if (r > body.radius) y = x * (body.radius / r);
      break;
    }
    case ShapeKind::Capsule: {
      const Vec3 axis(0, 0, std::clamp(x.z(), -body.half_length, body.half_length));
      const double r = (x - axis).norm();
      if (r > body.radius) y = axis + (x - axis) * (body.radius / r);
      break;
    }
    case ShapeKind::Cylinder: {  // a disc times a segment: clamp each
      const double r = std::hypot(x.x(), x.y());
      if (r > body.radius) y.x() *= body.radius / r, y.y() *= body.radius / r;
      y.z() = std::clamp(x.z(), -body.half_length, body.half_length);
      break;
    }
  }
  return q * y;
}

PairDistance::PairDistance(const Body& a, const Body& b) : a_(&a.impl()), b_(&b.impl()) {
  const ShapeKind ka = a_->kind, kb = b_->kind;
  const bool mesh_a = ka == ShapeKind::Mesh, mesh_b = kb == ShapeKind::Mesh;
  if (mesh_a && mesh_b) {
    path_ = DistancePath::TrianglesFcl;
  } else if (mesh_a || mesh_b) {
    swapped_ = mesh_b;
    const ShapeKind other = mesh_a ? kb : ka;
    if (other == ShapeKind::Box) path_ = DistancePath::MeshBox;
    else if (isRound(other)) path_ = DistancePath::MeshRound;
    else path_ = DistancePath::MeshCylinder;
  } else {
    path_ = DistancePath::ShapeShapeFcl;
  }
}

double PairDistance::margin(const Pose& qa, const Pose& qb) const {
  const double local = localExtent(qa, qb);
  const double world = qa.translation().norm() + qb.translation().norm() + a_->bounding_center.norm() +
                       b_->bounding_center.norm() + a_->bounding_radius + b_->bounding_radius;
  return kRoundingMargin * local + kPlacementMargin * world;
}

double PairDistance::marginBound(double reach_a, double reach_b) {
  // margin(): localExtent ≤ |ta| + |tb| + the rest by the triangle inequality, and the world
  // part is the same sum; 1e-6 more covers the rounding of both sums.
  return (1 + 1e-6) * (kRoundingMargin + kPlacementMargin) * (reach_a + reach_b);
}

double PairDistance::motionMargin(const Motion& a, const Motion& b) const {
  // Motion::poseAt adds c + τ v to the rotated t₀ − c: a few roundings of |c| and |v| beyond
  // margin()'s (a screw's axis point may be anywhere on its axis, far from the body); without
  // rotation it adds τ v to t₀ (and a static body's pose is exact). The rotation's own
  // rounding (about |τω| ulps of the body's distance from c) is not counted here: docs/ccd.md,
  // "Distance margin".
  auto rounding = [](const Motion& m) { return (m.angle() > 0 ? m.center().norm() : 0.0) + m.velocity().norm(); };
  return kPlacementMargin * (rounding(a) + rounding(b));
}

Separation PairDistance::operator()(const Pose& qa, const Pose& qb, bool check_containment, DistanceHint* hint) const {
  Separation s;
  switch (path_) {
    case DistancePath::TrianglesFcl: s = trianglesFcl(qa, qb, hint); break;
    case DistancePath::MeshBox: s = meshBox(qa, qb, check_containment, hint); break;
    case DistancePath::MeshRound: s = meshRound(qa, qb, hint); break;
    case DistancePath::MeshCylinder: s = meshCylinder(qa, qb, hint); break;
    case DistancePath::ShapeShapeFcl: s = shapesFcl(qa, qb); break;
  }
  // Both bounds are of the bodies as placed with rounded poses; the margin reaches the exact
  // placement. (A certified lower bound below the upper one — GJK's paths — needs it too.)
  s.lower = std::max(0.0, std::min(s.lower, s.upper) - margin(qa, qb));
  return s;
}

Separation PairDistance::trianglesFcl(const Pose& qa, const Pose& qb, DistanceHint* hint) const {
  const BvhModel* bvh_a = a_->triangles.get();
  const BvhModel* bvh_b = b_->triangles.get();
  fcl::DistanceRequest<double> request(true);
  fcl::DistanceResult<double> result;
  Separation s;
  bool settled = false;
  if (hint && hint->triangle_a >= 0 && hint->triangle_a < bvh_a->num_tris && hint->triangle_b >= 0 &&
      hint->triangle_b < bvh_b->num_tris) {
    // Start from the hinted pair, exactly as the traversal starts from its pair (0, 0): its
    // exact distance (in A's frame) enters the result, and the traversal keeps the smaller of
    // it and every pair it cannot prune. A DistanceResult accumulates over calls (FCL's
    // broadphase relies on that), so the answer is the one without the hint.
    const fcl::Triangle& ta = bvh_a->tri_indices[hint->triangle_a];
    const fcl::Triangle& tb = bvh_b->tri_indices[hint->triangle_b];
    const Pose b_in_a = qa.inverse(Eigen::Isometry) * qb;
    const Vec3 x[3] = {bvh_a->vertices[ta[0]], bvh_a->vertices[ta[1]], bvh_a->vertices[ta[2]]};
    const Vec3 y[3] = {b_in_a * bvh_b->vertices[tb[0]], b_in_a * bvh_b->vertices[tb[1]], b_in_a * bvh_b->vertices[tb[2]]};
    Vec3 p, q;
    const double d = triangleDistance(x, y, p, q);
    if (d > 0) {
      result.update(d, bvh_a, bvh_b, hint->triangle_a, hint->triangle_b, p, q);
    } else {
      // The hinted triangles touch: distance 0 (FCL would stop at once without moving the
      // points to world coordinates, so it is not called).
      s.upper = 0;
      s.point_a = qa * p, s.point_b = qa * q;
      settled = true;
    }
  }
  if (!settled) {
    // FCL's traversal, exact triangle distances at its leaves (mesh_mesh_distance.hpp).
    ExactMeshDistanceNode node;
    fcl::detail::initialize(node, *bvh_a, qa, *bvh_b, qb, request, result);
    fcl::detail::distance(&node);
    s = fromFcl(result, qa, qb, *a_, *b_);
    if (hint && result.o1 == bvh_a && result.o2 == bvh_b) hint->triangle_a = result.b1, hint->triangle_b = result.b2;
  }
  s.lower = s.upper;
  return s;
}

PairDistance::MeshAndShape PairDistance::meshAndShape(const Pose& qa, const Pose& qb, DistanceHint* hint) const {
  return {swapped_ ? *b_ : *a_, swapped_ ? *a_ : *b_, swapped_ ? qb : qa, swapped_ ? qa : qb,
          hint ? &(swapped_ ? hint->triangle_b : hint->triangle_a) : nullptr};
}

Separation PairDistance::meshShapeSeparation(double d, const Vec3& on_mesh, const Vec3& on_shape) const {
  Separation s;
  s.upper = s.lower = d;
  s.point_a = swapped_ ? on_shape : on_mesh;
  s.point_b = swapped_ ? on_mesh : on_shape;
  return s;
}

double PairDistance::localExtent(const Pose& qa, const Pose& qb) const {
  return (qb.translation() - qa.translation()).norm() + a_->bounding_center.norm() + b_->bounding_center.norm() +
         a_->bounding_radius + b_->bounding_radius;
}

double PairDistance::gjkTolerance(const Pose& qa, const Pose& qb) const {
  return kGjkTolerance * std::max(localExtent(qa, qb), 1e-300);
}

// Each mesh–primitive path starts from the hinted triangle (the mesh's, whichever body the mesh
// is; a primitive's slot is left as it is): its distance prunes the descent from the start, as in
// trianglesFcl.

Separation PairDistance::meshBox(const Pose& qa, const Pose& qb, bool check_containment, DistanceHint* hint) const {
  const MeshAndShape m = meshAndShape(qa, qb, hint);
  const Vec3& half_extents = m.shape.half_extents;
  BoxQuery query(m.mesh.triangles.get(), m.q_mesh.inverse(Eigen::Isometry) * m.q_shape, half_extents);
  search(query, *m.mesh.triangles, m.hint);
  double d = std::sqrt(query.best_sq);
  Vec3 pm = m.q_shape * query.on_mesh, pb = m.q_shape * query.on_box;
  if (check_containment && d > 0) {
    // A vertex inside the solid box. One of a triangle would have made that triangle's
    // distance, hence d, 0 (triangle_box.hpp measures against the solid box): only the
    // vertices that no triangle uses are left to look at.
    const Pose to_box = m.q_shape.inverse(Eigen::Isometry) * m.q_mesh;
    for (const Vec3& v : m.mesh.loose_vertices) {
      const Vec3 x = to_box * v;
      if ((x.cwiseAbs() - half_extents).maxCoeff() <= 0) {
        d = 0;
        pm = pb = m.q_shape * x;
        break;
      }
    }
  }
  return meshShapeSeparation(d, pm, pb);
}

Separation PairDistance::meshRound(const Pose& qa, const Pose& qb, DistanceHint* hint) const {
  const MeshAndShape m = meshAndShape(qa, qb, hint);
  const Body::Impl& round = m.shape;
  const Pose to_mesh = m.q_mesh.inverse() * m.q_shape;
  RoundQuery query{m.mesh.triangles.get(), Vec3::Zero(), Vec3::Zero(), round.kind == ShapeKind::Capsule};
  if (query.segment) {
    query.p = to_mesh * Vec3(0, 0, -round.half_length);
    query.q = to_mesh * Vec3(0, 0, round.half_length);
  } else {
    query.p = query.q = to_mesh.translation();
  }
  search(query, *m.mesh.triangles, m.hint);
  const double core = std::sqrt(query.best_sq);
  Vec3 on_round = query.on_core;
  if (core > 0) on_round += std::min(round.radius, core) * (query.on_mesh - query.on_core) / core;
  return meshShapeSeparation(std::max(0.0, core - round.radius), m.q_mesh * query.on_mesh, m.q_mesh * on_round);
}

Separation PairDistance::meshCylinder(const Pose& qa, const Pose& qb, DistanceHint* hint) const {
  const MeshAndShape m = meshAndShape(qa, qb, hint);
  const Body::Impl& cylinder = m.shape;
  CylinderQuery query{m.mesh.triangles.get(), static_cast<const fcl::Cylinder<double>*>(cylinder.geometry.get()),
                      m.q_mesh.inverse(Eigen::Isometry) * m.q_shape, Vec3::Zero(), Vec3::Zero(), cylinder.radius,
                      kGjkTolerance};
  query.p = query.pose * Vec3(0, 0, -cylinder.half_length);
  query.q = query.pose * Vec3(0, 0, cylinder.half_length);
  search(query, *m.mesh.triangles, m.hint);
  Separation s = meshShapeSeparation(std::max(0.0, query.best), m.q_mesh * query.on_mesh, m.q_mesh * query.on_cylinder);
  // Every triangle the search did not measure was pruned by a bound at least the distance
  // found then, which is at least the final one; the measured ones are certified.
  s.lower = std::clamp(query.lower, 0.0, s.upper);
  return s;
}

double PairDistance::supportGap(const Pose& rel, const Vec3& n) const {
  // For convex A and B and any unit n: dist(A, B) ≥ min over B of n·x − max over A of n·x.
  return -detail::primitiveSupport(*b_, rel, -n) - detail::primitiveSupport(*a_, Pose::Identity(), n);
}

double PairDistance::shapeAxesGap(const Pose& rel) const {
  // A's frame: A at the identity, B at rel. Boxes: their three face normals; capsules and
  // cylinders: their axis (z); each direction both ways.
  double best = 0;
  auto tryAxes = [&](const Body::Impl& body, const Mat3& to_a) {
    const int axes = body.kind == ShapeKind::Box ? 3 : body.kind == ShapeKind::Sphere ? 0 : 1;
    for (int k = 0; k < axes; ++k) {
      const Vec3 u = to_a.col(body.kind == ShapeKind::Box ? k : 2);
      best = std::max({best, supportGap(rel, u), supportGap(rel, -u)});
    }
  };
  tryAxes(*a_, Mat3::Identity());
  tryAxes(*b_, rel.linear());
  return best;
}

Separation PairDistance::shapesFcl(const Pose& qa, const Pose& qb) const {
  // In A's frame: GJK then sees the pair's own coordinates wherever the scene is, and its
  // stopping tolerance is relative to the pair's size (gjkTolerance).
  const Pose rel = qa.inverse(Eigen::Isometry) * qb;
  const Pose identity = Pose::Identity();
  fcl::DistanceRequest<double> request(true);
  request.distance_tolerance = gjkTolerance(qa, qb);
  request.gjk_solver_type = fcl::GST_INDEP;  // libccd's GJK distance stops at wrong pairs
  fcl::DistanceResult<double> result;
  fcl::distance(a_->geometry.get(), identity, b_->geometry.get(), rel, request, result);
  Separation s;
  const Vec3 pa = result.nearest_points[0], pb = result.nearest_points[1];  // A's frame
  if (result.min_distance > 0 && pa.allFinite() && pb.allFinite()) {
    // Upper bound: GJK's points moved onto their bodies (they are within its tolerance of
    // them): dist(A, B) ≤ dist(pa, A) + ‖pb − pa‖ + dist(pb, B), whatever GJK's accuracy.
    s.upper = (pb - pa).norm() + pointToBody(*a_, identity, pa) + pointToBody(*b_, rel, pb);
    // Lower bound: the support gap along the witness direction: for convex A and B and any
    // unit n, dist(A, B) ≥ min over B of n·x − max over A of n·x.
    const Vec3 d = pb - pa;
    const double len = d.norm();
    double gap = len > 0 ? supportGap(rel, d / len) : 0.0;
    // Near touching, GJK's direction is only as good as its tolerance against the distance
    // (a cylinder 1.5e-7 above a box 200 wide: no gap along it); a box's face normals and a
    // round body's axis, the directions of flat contacts, may certify more.
    if (gap < 0.5 * s.upper) gap = std::max(gap, shapeAxesGap(rel));
    s.lower = std::max(0.0, std::min(gap, s.upper));
    s.point_a = qa * pa, s.point_b = qa * pb;
    return s;
  }
  // GJK found the shapes overlapping: FCL's collision test (GJK and EPA) confirms it and gives
  // a point of the overlap as the witness of both. If it does not (GJK at its tolerance), the
  // pair has no certified distance here: 0 as the lower bound, no contact claimed.
  fcl::CollisionRequest<double> collision_request(1, true);
  collision_request.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResult<double> collision;
  fcl::collide(a_->geometry.get(), identity, b_->geometry.get(), rel, collision_request, collision);
  if (!collision.isCollision()) {  // the other solver (libccd's MPR), which catches thin overlaps INDEP's misses
    collision_request.gjk_solver_type = fcl::GST_LIBCCD;
    collision.clear();
    fcl::collide(a_->geometry.get(), identity, b_->geometry.get(), rel, collision_request, collision);
  }
  if (!collision.isCollision()) return hullsSeparation(qa, qb);
  // FCL calls shapes within its GJK tolerance "colliding" (a capsule or a cylinder 9e-8 above
  // a box 200 wide, and a contact at δ = 6e-8 was reported that far out). Its verdict stands
  // unless a certified bound proves the shapes apart: the cores' hulls, or the support gap
  // along the boxes' face normals, the round bodies' axes or FCL's contact normal (for a near
  // touch, the direction between the shapes).
  const fcl::Contact<double>& contact = collision.getContact(0);  // A's frame
  double proven = shapeAxesGap(rel);
  if (const Vec3 n = contact.normal; n.allFinite() && n.squaredNorm() > 0)
    proven = std::max({proven, supportGap(rel, n.normalized()), supportGap(rel, -n.normalized())});
  const Separation hulls = hullsSeparation(qa, qb);
  proven = std::max(proven, hulls.lower);
  if (proven > 0) {
    s = hulls;
    s.lower = proven;
    // FCL's point, projected onto both bodies, is often a closer pair than the hulls' (a
    // cylinder's are its prism's).
    const Vec3 pa = closestPrimitivePoint(*a_, identity, contact.pos);
    const Vec3 pb = closestPrimitivePoint(*b_, rel, contact.pos);
    if ((pb - pa).norm() < s.upper) s.upper = (pb - pa).norm(), s.point_a = qa * pa, s.point_b = qa * pb;
    s.upper = std::max(s.upper, proven);
    return s;
  }
  // Nothing proves them apart. A pair of their points, from FCL's point by alternating
  // projections (each step a point of A and one of B), shows how close they are: touching
  // shapes meet, and shapes within FCL's tolerance of touching end near their closest pair —
  // then that pair, not 0, is the upper bound (the loop claims contact only within δ of it,
  // else the turn is unresolved). Where the projections stall far from both (a deep overlap
  // of flat shapes converges slowly) FCL's overlap is no near-touch verdict, and stands.
  Vec3 on_b = closestPrimitivePoint(*b_, rel, contact.pos);
  Vec3 on_a = closestPrimitivePoint(*a_, identity, on_b);
  double gap = (on_b - on_a).norm();
  for (int i = 0; i < 64 && gap > 0; ++i) {
    const Vec3 next_b = closestPrimitivePoint(*b_, rel, on_a);
    const Vec3 next_a = closestPrimitivePoint(*a_, identity, next_b);
    const double next = (next_b - next_a).norm();
    if (!(next < gap)) break;
    on_a = next_a, on_b = next_b, gap = next;
  }
  // (FCL's collision request has a GJK tolerance of 1e-6, absolute: its near-touch verdicts
  // come within about that; ten times it, and relatively for huge pairs.)
  const double touching = 1e-5 + 1e-8 * localExtent(qa, qb);
  s.lower = 0.0;
  if (gap <= touching) {
    s.upper = gap;
    s.point_a = qa * on_a, s.point_b = qa * on_b;
  } else {
    s.upper = 0.0;
    s.point_a = s.point_b = qa * contact.pos;
  }
  return s;
}

Separation PairDistance::hullsSeparation(const Pose& qa, const Pose& qb) const {
  // Each body lies in its core's hull ⊕ a ball (Body::Impl::hull_points, inflation; a box,
  // sphere or capsule is exactly that, a cylinder lies in its circumscribed prism): the cores'
  // GJK with exact support values bounds the distance from below (hull_gap.hpp). From above:
  // its pair of core points, moved out by the radii along the line between them, and then
  // onto the bodies (dist(A, B) ≤ dist(p_A, A) + ‖p_B − p_A‖ + dist(p_B, B); the last terms
  // vanish but for a cylinder's prism).
  std::uint32_t ha = 0, hb = 0;
  const Vec3 start = qa * a_->bounding_center - qb * b_->bounding_center;
  const HullGap gap = hullGap(a_->hull_points, qa, b_->hull_points, qb, start, ha, hb);
  const double radii = a_->inflation + b_->inflation;
  Separation s;
  s.lower = std::max(0.0, gap.lower - radii);
  if (gap.upper - radii > 0 && (gap.hull_b - gap.hull_a).squaredNorm() > 0) {
    inflatedPoints(gap, a_->inflation, b_->inflation, s.point_a, s.point_b);
  } else {
    s.point_a = s.point_b = 0.5 * (gap.hull_a + gap.hull_b);
  }
  // Bodies that are their hulls ⊕ balls overlap once the cores are within the radii (GJK's
  // upper is a real core distance); a cylinder's prism proves nothing of the kind.
  if (a_->convex && b_->convex && gap.upper <= radii) s.upper = 0.0;
  else s.upper = (s.point_b - s.point_a).norm() + pointToBody(*a_, qa, s.point_a) + pointToBody(*b_, qb, s.point_b);
  s.lower = std::min(s.lower, s.upper);
  return s;
}

}  // namespace cdist::ccd::detail
