#pragma once
/// @file mesh.hpp
/// Triangle meshes, triangle soups and point sets, and reading them from files.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <cdist/pose.hpp>

namespace cdist {

/// A model: vertices and (possibly no) triangles indexing them. A mesh with no triangles is
/// a point set; DISP treats every model as the set of its vertices (a triangle soup and a
/// closed mesh alike), since the maximum displacement is attained at a vertex.
struct Mesh {
  std::vector<Vec3> vertices;                            ///< body coordinates
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into vertices
};

/// Reads every format that assimp reads (OBJ, STL, PLY, OFF, DAE, glTF, ...). All meshes of
/// the file's scene are merged into one, each transformed by its scene-graph node into the
/// file's own coordinates. Files with vertices and no faces (point sets) are accepted.
/// PLY, OFF and OBJ files are read by cdist's own strict readers, in double precision
/// (assimp reads them in float, accepts truncated files and misreads some numbers). PLY and
/// OFF are recognised by their first line (`ply`, `OFF`, `COFF`, …) whatever the file's
/// extension, OBJ by its extension `.obj`; in an OBJ file with faces, lines or points, the
/// vertices none of them uses are dropped (as assimp does). The other formats go through
/// assimp, whose coordinates are single precision. The path must name a regular file
/// (assimp opens it by name, so a pipe cannot serve).
/// @param[in] path the file to read
/// @throws Error FileNotFound (no such file, or not a regular file), UnreadableFile (not parsable),
///         EmptyModel (no vertices), NonFiniteValue (a NaN or infinite coordinate);
///         the message names the file.
Mesh loadMesh(const std::string& path);

/// How loadMesh places the meshes of a scene file.
struct MeshLoadOptions {
  /// true: apply the scene's root node transform too (the file's own coordinates). false:
  /// ignore it, as ROS does for URDF meshes (geometric_shapes, hence RViz and MoveIt) —
  /// COLLADA exporters often put a unit or axis change there. PLY, OFF, STL and OBJ files
  /// have no such transform.
  bool root_transform = true;
};

/// loadMesh with options.
Mesh loadMesh(const std::string& path, const MeshLoadOptions& options);

/// Checks that a mesh has at least one vertex, that every coordinate is finite and every
/// triangle index is in range. @param[in] what names the mesh in the error message.
/// @throws Error EmptyModel, NonFiniteValue or InvalidArgument.
void validateMesh(const Mesh& mesh, const std::string& what);

/// The largest distance between any two vertices' axis-aligned extents (the bounding-box
/// diagonal); 0 for a single point. Used to scale absolute tolerances.
double modelSize(const std::vector<Vec3>& points);

}  // namespace cdist
