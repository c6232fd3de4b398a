#pragma once
// A strict reader of PLY files (ASCII, binary little- and big-endian), used by loadMesh in
// place of assimp's: assimp 5.2 reads a truncated PLY without complaint (it fills the missing
// data with whatever follows), and reads coordinates into float. This reader checks every
// count against the data, keeps double precision, and names the file and line (ASCII) or
// byte offset (binary) of what is wrong.
#include <string>

#include <cdist/mesh.hpp>

namespace cdist::detail {

/// Parses `data`, the whole of the PLY file `path` (loadMesh reads the file once, so that
/// it is opened once). Reads the `vertex` element's x, y, z (any numeric type) and the
/// `face` element's `vertex_indices` (or `vertex_index`) lists, fanning polygons into
/// triangles and ignoring faces of fewer than three indices. Other elements and properties
/// are skipped (an element without properties holds no data). A file with no `face` element
/// (or an empty one) gives a point set. The header must say `format ... 1.0`, and an element
/// must not declare a property name twice.
/// @throws Error UnreadableFile or EmptyModel, naming `path`.
Mesh readPly(const std::string& path, const std::string& data);

}  // namespace cdist::detail
