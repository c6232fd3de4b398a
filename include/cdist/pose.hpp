#pragma once
/// @file pose.hpp
/// Configurations of a rigid body. A configuration (pose) q = (R, t) is the rigid transform
/// that takes body coordinates to world coordinates: p_world = R p_body + t.

#include <Eigen/Geometry>

// cdist's classes hold fixed-size Eigen objects, whose alignment, hence the classes' layout,
// follows EIGEN_MAX_STATIC_ALIGN_BYTES (otherwise set by the architecture flags: 64 under
// -march=native with AVX-512). The library is built with 16, and a program compiled with
// another value would read its objects at the wrong offsets. cdist's CMake targets and
// pkg-config files define it for you.
#if EIGEN_MAX_STATIC_ALIGN_BYTES != 16
#error "cdist is built with EIGEN_MAX_STATIC_ALIGN_BYTES=16: compile with -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 (cdist's CMake targets and pkg-config flags carry it), before any Eigen header"
#endif

namespace cdist {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A rigid transform (rotation + translation), body to world. Its linear part must be a
/// rotation matrix (orthonormal, determinant +1, to rounding): cdist checks that poses are
/// finite, not that they are rigid (a scaled or sheared matrix gives meaningless distances).
/// makePose builds one from any non-zero quaternion.
using Pose = Eigen::Isometry3d;

/// `v` scaled to unit length, for every finite non-zero v — components of 1e308 or
/// subnormal ones included, where v / v.norm() overflows, underflows or rounds off the unit
/// sphere: v is first divided by its largest component. The zero vector gives zero.
template <class Derived>
typename Derived::PlainObject unitVector(const Eigen::MatrixBase<Derived>& v) {
  using Plain = typename Derived::PlainObject;
  const double largest = v.cwiseAbs().maxCoeff();
  if (!(largest > 0)) return Plain::Zero(v.rows(), v.cols());
  const Plain scaled = v / largest;
  return scaled / scaled.norm();
}

/// Builds a pose from a translation and a quaternion (scalar first: w, x, y, z). The
/// quaternion need not be of unit length; it is normalised.
/// @throws Error (NonFiniteValue) if any number is NaN or infinite,
///         Error (InvalidArgument) if the quaternion is zero (any other finite length is
///         normalised, subnormal components and 1.7e308 included).
Pose makePose(const Vec3& translation, double qw, double qx, double qy, double qz);

/// Builds a pose from seven numbers `x y z qw qx qy qz` (the file format of FORMATS.md).
/// @throws Error as makePose.
Pose makePose(const double xyz_wxyz[7]);

/// Checks that a pose holds only finite numbers (its rotation and translation).
/// @param[in] what  how the message names the pose, e.g. "q0"
/// @throws Error (NonFiniteValue) "<what> is not finite" if any is NaN or infinite.
void requireFinitePose(const Pose& q, const char* what);

/// The relative motion taking the placement q0 to q1, acting on world points:
/// p ↦ R p + t with R = R1 R0ᵀ and t = t1 − R t0, so that q1 = relativeMotion(q0, q1) * q0.
Pose relativeMotion(const Pose& q0, const Pose& q1);

}  // namespace cdist
