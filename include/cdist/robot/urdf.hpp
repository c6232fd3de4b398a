#pragma once
/// @file urdf.hpp
/// Reading robots from URDF files (parsed with urdfdom; the file order of the joints, which
/// urdfdom does not keep, and line numbers for error messages come from a scan of the XML).
///
/// What is read: links, joints (revolute, continuous, prismatic, fixed, floating, planar),
/// joint origins (xyz, rpy), axes, mimic tags, and every `<collision>` element of every link
/// (`<visual>` and `<inertial>` are ignored). Collision geometry becomes points in the link
/// frame (the collision `<origin>` applied):
///  - `<mesh filename=... scale=...>`: every vertex of the file (any format assimp reads;
///    COLLADA files in their native coordinates — the `<up_axis>` root rotation is ignored,
///    as ROS does), scaled per axis;
///  - `<box size=...>`: its 8 corners (exact);
///  - `<cylinder>`: a conservative model — the corners of a regular 32-gon prism
///    circumscribing it (radius r / cos(π/32), up to 0.5 % larger than the cylinder);
///  - `<sphere>`: a conservative model — the vertices of a polytope circumscribing it (a
///    scaled 162-vertex geodesic sphere, up to 2 % larger than the sphere).
/// The polytopes contain the true shapes, so the DISP computed for them is never smaller
/// than the true DISP of the shape (DISP grows with the set), and exceeds it by at most the
/// stated factor.
///
/// Mesh file names: `package://NAME/REST` resolves to DIR/REST for the first of
/// (1) a `--package NAME=DIR` entry of UrdfOptions::packages, (2) each folder F of the
/// environment variable CDIST_PACKAGE_PATH (colon-separated): F/NAME/REST, or F/REST when F's
/// own folder name is NAME, (3) the folder above the URDF's folder (the usual ROS layout
/// NAME/urdf/ROBOT.urdf), as F/REST when that folder is named NAME or otherwise as well, then
/// as F/../NAME/REST (a sibling package); the first existing file wins. `file://ABS` is an absolute path; anything else is relative to
/// the URDF's folder.

#include <map>
#include <string>

#include <cdist/robot/robot_model.hpp>

namespace cdist::robot {

/// Options of the URDF reader.
struct UrdfOptions {
  /// Package folders given explicitly (NAME → DIR), searched before CDIST_PACKAGE_PATH.
  std::map<std::string, std::string> packages;
  /// Read CDIST_PACKAGE_PATH from the environment (tests turn this off for reproducibility).
  bool use_environment = true;
};

/// Reads a URDF file.
/// @param[in] path    the URDF file
/// @param[in] options package folders
/// @throws Error FileNotFound (no URDF, or a mesh file not found — the message lists the
///         places searched), UnreadableFile (not XML, or rejected by urdfdom — with its
///         message), InvalidModel (unknown joint type, cycles, several roots, a joint naming a
///         missing link, a bad mimic — naming the joint or link and the line), and the
///         errors of loading a mesh.
RobotModel loadUrdf(const std::string& path, const UrdfOptions& options = {});

/// Reads a URDF document from a string; relative mesh paths and the package fallback are
/// resolved as if the document were the file `path` (which need not exist).
/// @throws Error as loadUrdf.
RobotModel loadUrdfString(const std::string& xml, const std::string& path, const UrdfOptions& options = {});

/// Resolves a URDF mesh file name (see the file comment) to an existing file.
/// @param[in] uri        the `filename` attribute
/// @param[in] urdf_path  the URDF file it appears in
/// @throws Error FileNotFound listing the candidates tried.
std::string resolveMeshPath(const std::string& uri, const std::string& urdf_path, const UrdfOptions& options = {});

}  // namespace cdist::robot
