#pragma once
/// @file robot_model.hpp
/// An articulated model (a robot): a tree of rigid links connected by joints, with the
/// collision geometry of each link as a point set in the link's own frame, and its forward
/// kinematics. Built from a URDF file (cdist/robot/urdf.hpp) or directly from its parts.
///
/// Joint vector: the values of the *actuated* joints — every joint that is neither fixed nor
/// a mimic — in the order in which they were given (for URDF: the order of appearance in
/// the file). A revolute, continuous or prismatic joint takes 1 value (radians or metres), a
/// planar joint 3 (x, y, yaw), a floating joint 7 (a pose x y z qw qx qy qz; the quaternion
/// need not be unit, it is normalised).

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <cdist/mesh.hpp>
#include <cdist/pose.hpp>

namespace cdist::robot {

/// The kinds of joint of URDF.
enum class JointType {
  Fixed,       ///< no motion
  Revolute,    ///< rotation about the axis (limited range in URDF: FK and DISP ignore the limits, robot CCD checks them)
  Continuous,  ///< rotation about the axis, unlimited
  Prismatic,   ///< translation along the axis
  Floating,    ///< free rigid motion: 7 values x y z qw qx qy qz
  Planar,      ///< motion in the plane normal to the axis: 3 values x, y (along plane_u, plane_v), yaw
};

/// The URDF name of a joint type ("revolute", ...).
const char* toString(JointType type) noexcept;

/// How many values a joint of this type takes in the joint vector (0 for Fixed).
int jointValueCount(JointType type) noexcept;

/// True for the one-value joints that rotate (Revolute, Continuous).
inline bool isRotational(JointType type) noexcept {
  return type == JointType::Revolute || type == JointType::Continuous;
}

/// One joint: it places its child link relative to its parent link.
/// child pose = parent pose · origin · motion(value), where motion(value) is a rotation about
/// `axis` by the value (revolute, continuous), a translation along `axis` (prismatic), the
/// pose itself (floating), or Trans(x·plane_u + y·plane_v) · Rot(axis, yaw) (planar).
struct Joint {
  std::string name;                  ///< unique name
  JointType type = JointType::Fixed; ///< kind of motion
  int parent_link = -1;              ///< index into RobotModel::links()
  int child_link = -1;               ///< index into RobotModel::links()
  Pose origin = Pose::Identity();    ///< joint frame in the parent link's frame
  Vec3 axis = Vec3::UnitX();         ///< axis in the joint frame (rotation, translation or plane normal); any finite
                                     ///< non-zero length, RobotModel normalises it
  Vec3 plane_u = Vec3::UnitY();      ///< planar joints: unit in-plane direction of the x value
  Vec3 plane_v = Vec3::UnitZ();      ///< planar joints: unit in-plane direction of the y value (axis × plane_u)
  /// Index of the joint's first value in the joint vector; -1 for fixed and mimic joints.
  int value_index = -1;
  /// Mimic joints: the actuated joint (index into RobotModel::joints()) whose value v drives
  /// this one as multiplier · v + offset; -1 otherwise. Chains of mimics are resolved to the
  /// actuated joint at their end.
  int mimic_of = -1;
  double mimic_multiplier = 1.0;     ///< see mimic_of
  double mimic_offset = 0.0;         ///< see mimic_of
  /// The URDF `<limit lower upper>` of one-value joints (−∞, +∞ when absent or continuous).
  /// Forward kinematics and DISP do not enforce them; robot CCD checks them by default
  /// (RobotModel::checkJointLimits).
  double lower = -HUGE_VAL;
  double upper = HUGE_VAL;           ///< see lower
};

/// The kinds of URDF collision geometry.
enum class ShapeType {
  Mesh,      ///< a triangle mesh (or soup) read from a file
  Box,       ///< a box centred on its frame's origin, full side lengths `size`
  Cylinder,  ///< a solid cylinder along its frame's z axis, centred: radius size.x(), length size.y()
  Sphere,    ///< a solid sphere centred on its frame's origin, radius size.x()
};

/// One collision element of a link, as the CCD layer needs it (DISP only needs Link::points).
struct CollisionShape {
  ShapeType type = ShapeType::Box;  ///< the kind of geometry
  Pose origin = Pose::Identity();   ///< the element's frame in the link frame (URDF `<collision><origin>`)
  Vec3 size = Vec3::Zero();         ///< box: sides; cylinder: (radius, length, 0); sphere: (radius, 0, 0); mesh: unused
  /// Mesh elements: vertices (scaled as the URDF says) and triangles, in the element's frame.
  Mesh mesh;
};

/// One link: a rigid body with (possibly no) collision geometry.
struct Link {
  std::string name;                ///< unique name
  int parent_joint = -1;           ///< index into RobotModel::joints(); -1 for the root
  /// Collision geometry as points in the link frame: all collision elements merged (mesh
  /// vertices, box corners, polytopes circumscribing cylinders and spheres — see urdf.hpp).
  /// Empty: the link has no collision geometry and is ignored by DISP.
  std::vector<Vec3> points;
  std::size_t triangles = 0;       ///< number of collision triangles (primitives counted as their polytopes)
  /// The collision elements themselves (their triangles or primitive shapes), for CCD. Filled
  /// by the URDF reader and by addCollisionShape(); a link built with `points` only can be
  /// used for DISP but not for CCD.
  std::vector<CollisionShape> shapes;
};

/// Appends a collision element to a link: to `shapes`, and its point model (mesh vertices,
/// box corners, the circumscribing polytopes of urdf.hpp for cylinders and spheres, all placed
/// by `shape.origin`) to `points`, and its triangle count to `triangles`.
/// @throws Error NonFiniteValue (a non-finite size or origin), InvalidArgument (a negative
///         size — zero sizes are allowed, as for ccd::Body —, a mesh without vertices or with
///         a triangle index out of range), naming `what`.
void addCollisionShape(Link& link, CollisionShape shape, const std::string& what = "collision shape");

/// A tree of links and joints with forward kinematics. Immutable once built.
class RobotModel {
 public:
  /// Builds a model from its parts and checks it: every joint names existing links; every
  /// link has at most one parent joint; exactly one root; every link reachable from it (no
  /// cycles, nothing disconnected); unique names; finite non-zero axes (normalised here); mimic joints refer to
  /// one-value joints and do not form a cycle. Links and joints are reordered parent before
  /// child (root first); `value_index` is assigned in the given order of the actuated joints.
  /// @param[in] links   the links (parent_joint is ignored and recomputed)
  /// @param[in] joints  the joints, in the order that defines the joint vector; `mimic_of`
  ///                    indexes this vector
  /// @param[in] what    names the source (e.g. the URDF file) in error messages
  /// @throws Error InvalidModel with a message naming the links or joints involved.
  RobotModel(std::vector<Link> links, std::vector<Joint> joints, const std::string& what = "robot model");

  /// Links, parent before child; links()[0] is the root.
  const std::vector<Link>& links() const { return links_; }
  /// Joints in the order of their child links: joints()[k - 1] is the parent joint of
  /// links()[k] (k ≥ 1).
  const std::vector<Joint>& joints() const { return joints_; }
  /// Indices into joints() of the actuated joints, in joint-vector order.
  const std::vector<int>& actuatedJoints() const { return actuated_; }
  /// Length of the joint vector (the number of values, e.g. 9 for a planar base + 6 arm joints).
  std::size_t jointVectorSize() const { return dof_; }
  /// Number of degrees of freedom (a floating joint counts 6, a planar joint 3).
  std::size_t degreesOfFreedom() const;
  /// The index of the link with this name, or -1.
  int linkIndex(const std::string& name) const;
  /// The source named in error messages.
  const std::string& sourceName() const { return what_; }

  /// Checks a joint vector's length and that every value is finite and every floating
  /// joint's quaternion is non-zero. @throws Error InvalidArgument / NonFiniteValue, naming
  /// the expected length and the joint.
  void checkJointVector(const double* q, std::size_t size) const;

  /// Checks that every actuated revolute or prismatic joint with a URDF `<limit>` is within
  /// [lower, upper] (up to 1e-9 × max(1, |limit|), for values printed and read back). A
  /// straight joint-space segment between two vectors within the limits stays within them
  /// (the limits form a box), so checking a segment's ends checks all of it. Mimic joints are
  /// not checked (their values follow their source's).
  /// @param[in] q     jointVectorSize() values (checked with checkJointVector first)
  /// @param[in] what  names the vector in the message (e.g. "--from")
  /// @throws Error InvalidArgument naming the joint, its value and its limits.
  void checkJointLimits(const double* q, const std::string& what) const;

  /// Forward kinematics: the pose (link frame → base frame, the root's frame) of every link.
  /// Does not allocate and does not check q (call checkJointVector once for untrusted input).
  /// @param[in]  q      jointVectorSize() values
  /// @param[out] poses  links().size() poses, poses[k] for links()[k]
  void forwardKinematics(const double* q, Pose* poses) const;
  /// Forward kinematics with checking. @throws Error as checkJointVector.
  std::vector<Pose> forwardKinematics(const std::vector<double>& q) const;
  /// Forward kinematics of two links and the links between them and the root only (what a
  /// bound on one link or one link pair needs): poses[k] is set for those links and left as
  /// it was for every other link. As the full version, it neither allocates nor checks q.
  /// @param[in]  q               jointVectorSize() values
  /// @param[out] poses           links().size() poses
  /// @param[in]  link_a, link_b  indices of links() (−1: none)
  void forwardKinematics(const double* q, Pose* poses, int link_a, int link_b) const;

  /// The motion of one joint for a given joint vector: motion(value) of the Joint docs
  /// (identity for fixed joints). Mimic joints take their source's value. A floating joint's
  /// quaternion is normalised; a zero one gives no rotation.
  /// @throws Error (InvalidArgument) if `joint` is not an index of joints().
  Pose jointMotion(int joint, const double* q) const;

 private:
  void placeLink(std::size_t k, const double* q, Pose* poses) const;  // link k from its parent's pose

  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> subtree_end_;  // links k … subtree_end_[k] − 1 are link k's subtree
  std::vector<int> actuated_;
  std::size_t dof_ = 0;
  std::string what_;
};

}  // namespace cdist::robot
