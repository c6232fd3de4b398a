#pragma once
// The support function of a placed primitive in closed form: the exact largest value of n·x
// over a box, sphere, capsule or solid cylinder (a cylinder exactly, not its hull's prism).
#include <cmath>

#include "body_impl.hpp"

namespace cdist::ccd::detail {

/// max over a solid cylinder (centre, unit axis, half length, radius) of n·x (n need not be
/// unit): the end along the axis and the rim across it.
inline double cylinderSupport(const Vec3& centre, const Vec3& axis, double half_length, double radius, const Vec3& n) {
  const double along = n.dot(axis);
  return n.dot(centre) + std::abs(along) * half_length + radius * n.cross(axis).norm();
}

/// max over the primitive `body` placed at `q` of n·x, in the frame q maps into (n need not be
/// unit). Not defined for meshes (returns 1e300).
inline double primitiveSupport(const Body::Impl& body, const Pose& q, const Vec3& n) {
  const Vec3 nb = q.linear().transpose() * n;
  const double base = n.dot(q.translation());
  switch (body.kind) {
    case ShapeKind::Box: return base + nb.cwiseAbs().dot(body.half_extents);
    case ShapeKind::Sphere: return base + body.radius * n.norm();
    case ShapeKind::Capsule: return base + std::abs(nb.z()) * body.half_length + body.radius * n.norm();
    case ShapeKind::Cylinder: return cylinderSupport(q.translation(), q.linear().col(2), body.half_length, body.radius, n);
    case ShapeKind::Mesh: break;
  }
  return 1e300;
}

}  // namespace cdist::ccd::detail
