#pragma once
// Internal: the point sets of URDF collision elements (see cdist/robot/urdf.hpp for the
// vertex models of the primitives) and reading mesh files the way ROS does.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <cdist/pose.hpp>

namespace cdist::robot::detail {

/// Points of a collision element and its triangle count.
struct ElementPoints {
  std::vector<Vec3> points;
  std::size_t triangles = 0;
  /// Meshes only: the triangles (polygons fanned), indexing `points`.
  std::vector<std::array<std::uint32_t, 3>> faces;
};

/// The 8 corners of a box of full side lengths `size`, centred on the origin.
ElementPoints boxPoints(const Vec3& size);
/// A regular prism circumscribing the cylinder of this radius and length (axis z, centred).
ElementPoints cylinderPoints(double radius, double length);
/// A geodesic polytope circumscribing the sphere of this radius (centred).
ElementPoints spherePoints(double radius);
/// By how much (a factor ≥ 1) the sphere model's farthest vertex exceeds the radius.
double sphereModelExcess();
/// Number of sides of the cylinder model's polygon.
constexpr int kCylinderSides = 32;

/// Reads a mesh file with cdist::loadMesh (PLY and OFF in double precision), every mesh of
/// the scene placed by its nodes below the root; the root node's transform and COLLADA's
/// up-axis rotation are ignored (as ROS does). Scales each coordinate.
/// @throws Error FileNotFound, UnreadableFile, EmptyModel, NonFiniteValue (naming the file).
ElementPoints loadMeshPoints(const std::string& path, const Vec3& scale);

}  // namespace cdist::robot::detail
