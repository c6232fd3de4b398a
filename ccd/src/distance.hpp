#pragma once
// The distance of two placed bodies, with a certified lower bound (ccd.hpp, "Distances").
// Built once per pair: the constructor chooses the path by the two shapes.
#include <cdist/ccd/body.hpp>
#include <cdist/ccd/ccd.hpp>
#include <cdist/ccd/motion.hpp>
#include <cdist/error.hpp>

namespace cdist::ccd::detail {

/// How the exact distance of a pair is computed.
enum class DistancePath {
  TrianglesFcl,    // mesh–mesh: FCL's BVH traversal over both triangle sets, exact triangle distances
  MeshBox,         // mesh–box: own BVH traversal, exact triangle–box distances
  MeshRound,       // mesh–sphere, mesh–capsule: own BVH traversal, point/segment–triangle
  MeshCylinder,    // mesh–cylinder: own BVH traversal, capsule bounds prune, GJK per surviving triangle
  ShapeShapeFcl,   // two primitives: FCL (GJK or closed form), certified by a support gap
};

/// The distance of a world point to the body placed at q: to a mesh's triangles, to a solid
/// primitive (0 inside). Cheap: one BVH descent for a mesh, closed forms otherwise.
double pointToBody(const Body::Impl& body, const Pose& q, const Vec3& point);

/// The point of a solid primitive (box, sphere, capsule, cylinder) placed at q closest to a
/// world point (the point itself inside); a mesh body gives the point back unchanged.
Vec3 closestPrimitivePoint(const Body::Impl& body, const Pose& q, const Vec3& point);

/// What a loop carries from one exact distance of a pair to the next: the closest triangles
/// found (indices into the meshes' triangle BVHs; −1: none yet, or the body is a primitive).
/// The next call starts from their distance at the new poses — a real distance of two surface
/// points, so an upper bound of the answer — and the traversal (FCL's for two meshes, cdist's
/// for a mesh and a primitive) then prunes every bounding volume that cannot beat it. Near contact, where the loop's steps are small and the closest pair
/// changes little, that is most of the traversal. One per loop (per query and pair).
struct DistanceHint {
  int triangle_a = -1, triangle_b = -1;
};

/// The error for a tolerance δ that the rounding margin of a scene does not leave room for
/// (δ must exceed 4 × margin): `who` is "CCD" or "robot CCD", `options` the struct whose
/// `tolerance` sets δ ("CcdOptions", "RobotCcdOptions").
Error toleranceTooSmall(const char* who, const char* options, double delta, double margin);

class PairDistance {
 public:
  PairDistance(const Body& a, const Body& b);

  /// The distance of A at qa and B at qb. `check_containment`: also detect a mesh lying
  /// inside a box (solid) with no triangle touching it — needed only at τ = 0 (later, by
  /// continuity, the surfaces would have to touch first).
  /// `hint` (in/out, optional): see DistanceHint; used by every path with a mesh.
  /// The answer is the same with or without it.
  Separation operator()(const Pose& qa, const Pose& qb, bool check_containment, DistanceHint* hint = nullptr) const;

  /// The safety margin at these poses (see docs/ccd.md): rounding of the distance in the
  /// pair's own frame plus that of the world coordinates.
  double margin(const Pose& qa, const Pose& qb) const;
  /// An upper bound on margin(qa, qb) of any pair whose bodies reach at most `reach_a` and
  /// `reach_b` from the origin, where a body's reach is |its pose's translation| + |its
  /// bounding centre (body coordinates)| + its bounding radius: what lets a caller rule out
  /// many pairs at once (the robot query's obstacle pass) without their margins.
  static double marginBound(double reach_a, double reach_b);
  /// A body's reach at `pose`, as marginBound counts it.
  static double reach(const Body& body, const Pose& pose) {
    return pose.translation().norm() + body.boundingCenter().norm() + body.boundingRadius();
  }
  /// What placing the bodies by these motions (Motion::poseAt) adds to margin() at every pose
  /// along them: rounding of the motions' centres and displacements.
  double motionMargin(const Motion& a, const Motion& b) const;

  DistancePath path() const { return path_; }

 private:
  Separation trianglesFcl(const Pose& qa, const Pose& qb, DistanceHint* hint) const;
  Separation meshBox(const Pose& qa, const Pose& qb, bool check_containment, DistanceHint* hint) const;
  Separation meshRound(const Pose& qa, const Pose& qb, DistanceHint* hint) const;
  Separation meshCylinder(const Pose& qa, const Pose& qb, DistanceHint* hint) const;
  Separation shapesFcl(const Pose& qa, const Pose& qb) const;
  // Two primitives in A's frame (B at rel): the support gap along the unit n, a lower bound
  // of their distance; and the best such gap along the boxes' face normals and the round
  // bodies' axes.
  double supportGap(const Pose& rel, const Vec3& n) const;
  double shapeAxesGap(const Pose& rel) const;
  // Two primitives by their cores' hulls (a cylinder's: its prism): what shapesFcl falls back
  // to where FCL's GJK and collision tests disagree.
  Separation hullsSeparation(const Pose& qa, const Pose& qb) const;

  // A mesh–primitive path's two bodies, whichever of A and B the mesh is, with their poses and
  // the hint's slot for the mesh (null without a hint).
  struct MeshAndShape {
    const Body::Impl& mesh;
    const Body::Impl& shape;
    const Pose& q_mesh;
    const Pose& q_shape;
    int* hint;
  };
  MeshAndShape meshAndShape(const Pose& qa, const Pose& qb, DistanceHint* hint) const;
  // The separation of distance d (lower = upper) with the closest points of the mesh and of the
  // primitive (world), put back in A, B order.
  Separation meshShapeSeparation(double d, const Vec3& on_mesh, const Vec3& on_shape) const;
  // The pair's size in the frame its GJK runs compute in (A's, or the mesh's): the distance
  // of the placed centres plus the bounding balls.
  double localExtent(const Pose& qa, const Pose& qb) const;
  // The distance tolerance FCL's GJK runs with at these poses (see kGjkTolerance).
  double gjkTolerance(const Pose& qa, const Pose& qb) const;

  const Body::Impl* a_;
  const Body::Impl* b_;
  DistancePath path_;
  bool swapped_ = false;  // the mesh of a MeshBox / MeshRound / MeshCylinder path is B
};

}  // namespace cdist::ccd::detail
