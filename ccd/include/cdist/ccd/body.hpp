#pragma once
/// @file body.hpp
/// A rigid body for continuous collision detection: its FCL geometry (a triangle mesh as a
/// `fcl::BVHModel<fcl::OBBRSS>`, or one of FCL's primitives box, sphere, capsule, cylinder)
/// together with its DISP model (a cdist::RigidModel over a point set P and an inflation
/// radius r: the body lies inside P ⊕ ball(r), the Minkowski sum).
///
/// DISP models of the shapes (body coordinates; FCL's conventions: centred at the origin,
/// capsule and cylinder along z):
/// - mesh: its vertices (Theorem 1: the hull vertices realise every maximum), r = 0. A mesh is
///   a triangle soup: its distance to another body is the distance of its triangles, as FCL
///   computes it. A closed convex mesh (its triangles cover the boundary of its convex hull,
///   e.g. a convex hull's own facets; recognised when built) is measured by the CCD loop
///   with the hulls alone, which is the same distance once the hulls are apart.
/// - box: its 8 corners, r = 0 (exact).
/// - sphere: P = {0}, r = radius (exact).
/// - capsule: P = the two end points of its segment, r = radius (exact: a capsule IS that
///   Minkowski sum, and a distance to a line is convex along the segment).
/// - cylinder: the 2 × 64 corners of the prism circumscribed about it, r = 0 (conservative:
///   the prism contains the cylinder; it overestimates a distance to a line by at most
///   radius · (1 / cos(π/64) − 1) ≈ 0.0012 · radius).
///
/// A Body is immutable after construction; copies share the preprocessed data, and every
/// const member may be called from many threads at once.
///
/// Building one costs (bench/ccd/body_build_bench.cpp, docs/ccd_benchmarks.md "Building
/// bodies"): about 1.2 µs for a sphere or capsule, 5 µs for a box, 0.16 ms for a cylinder
/// (the hulls of a box and of the cylinder's prism are known, so they are checked instead of
/// computed; flat or nearly flat ones, a size below 1e-6 of the largest, take the general
/// path: 35 µs and 0.7 ms), and for a mesh about 4–8 µs and 0.4–0.6 KB per triangle, most of
/// both FCL's OBBRSS tree. Build a body once per model and copy it for every object that
/// uses the model.

#include <cdist/disp.hpp>
#include <cdist/mesh.hpp>
#include <cdist/pose.hpp>

#include <fcl/geometry/collision_geometry.h>

#include <memory>
#include <string>

namespace cdist::ccd {

/// The kind of geometry of a body.
enum class ShapeKind { Mesh, Box, Sphere, Capsule, Cylinder };

/// The name used in scene files: "mesh", "box", "sphere", "capsule", "cylinder".
const char* toString(ShapeKind kind) noexcept;

/// A rigid body: FCL geometry + DISP model (see the file comment).
class Body {
 public:
  /// A triangle mesh (or soup). The mesh is scaled uniformly by `scale` about its origin. A
  /// mesh without triangles is a point set: the body is its points. (In a mesh with
  /// triangles, vertices that no triangle uses count only for a mesh inside a solid box.)
  /// @throws Error EmptyModel, NonFiniteValue, InvalidArgument (bad index, scale ≤ 0).
  static Body mesh(const Mesh& mesh, double scale = 1.0);
  /// An axis-aligned box centred at the origin. @param[in] sides full side lengths, all ≥ 0
  /// (zero sides give a rectangle, a segment or a point).
  static Body box(const Vec3& sides);
  /// A sphere centred at the origin. @param[in] radius ≥ 0 (0: a point).
  static Body sphere(double radius);
  /// A capsule along z centred at the origin: the segment from (0, 0, −length/2) to
  /// (0, 0, length/2) inflated by `radius` (FCL's convention). radius ≥ 0 (0: the segment), length ≥ 0.
  static Body capsule(double radius, double length);
  /// A solid cylinder along z centred at the origin, height `length`. radius ≥ 0, length ≥ 0
  /// (0: a segment, resp. a disc).
  /// The primitives' sizes must be finite and at most 1e150 (as mesh coordinates must be:
  /// squared distances would overflow). @throws Error NonFiniteValue, InvalidArgument.
  static Body cylinder(double radius, double length);

  /// The kind of geometry.
  ShapeKind kind() const;
  /// The shape's parameters as given: box (sx, sy, sz); sphere (r, 0, 0); capsule and
  /// cylinder (r, length, 0); mesh (scale, 0, 0).
  const Vec3& parameters() const;
  /// The (scaled) mesh of a Mesh body, as measured (a point set's points as triangles of three
  /// equal corners); empty for primitives.
  const Mesh& triangleMesh() const;

  /// True for a Mesh body recognised as a closed convex surface (its triangles cover its
  /// hull's boundary, after welding exact copies of vertices; vertices inside faces or on
  /// edges allowed): the CCD loop measures it by its hull alone, ~10× faster than a general
  /// mesh. False for every other mesh (measured with FCL's BVH distance) and for primitives.
  bool isClosedConvexMesh() const;

  /// The DISP model of the point set P (body coordinates).
  const RigidModel& dispModel() const;
  /// The inflation radius r: the body lies inside P ⊕ ball(r).
  double inflation() const;

  /// η: an upper bound (exact except for the cylinder, see above) on the largest distance of
  /// the body to a line (body coordinates): P's maximum from the DISP engine plus r.
  /// A zero direction means the distance to the point.
  double maxDistanceToLine(const Vec3& point, const Vec3& direction) const;

  /// Centre and radius of a ball (body coordinates) holding the body: the cheapest lower
  /// bound of a distance is ‖c_A − c_B‖ − r_A − r_B.
  const Vec3& boundingCenter() const;
  /// Radius of the bounding ball about boundingCenter().
  double boundingRadius() const;

  /// The FCL geometry (BVHModel<OBBRSS> or the primitive), for fcl::distance / fcl::collide.
  /// A point-set body's model holds each point as a triangle of three equal corners, which
  /// FCL's own distance and collision do not measure correctly (they report contact where
  /// the points are apart): use CcdChecker::separation for such bodies.
  /// Every copy of the body shares this one geometry, and FCL's `CollisionObject` constructor
  /// writes to it (computeLocalAABB rewrites the bounding box that the body already
  /// computed): wrap it in `CollisionObject`s from one thread at a time, or before other
  /// threads use the body. cdist's own queries only read it.
  const std::shared_ptr<fcl::CollisionGeometry<double>>& fclGeometry() const;

  struct Impl;
  /// Internal data, used by the CCD checker.
  const Impl& impl() const { return *impl_; }

 private:
  explicit Body(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace cdist::ccd
