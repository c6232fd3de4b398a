#pragma once
// Internal to the CLI: the rigid model of a mesh file, with errors that name the file.

#include <cdist/disp.hpp>
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include <string>

namespace cdist::cli {

/// RigidModel(mesh), its errors (a coordinate beyond 1e150, a size below 1e-150: they name
/// the vertex, not the file) prefixed with `name`, the mesh file, and keeping their code.
inline RigidModel rigidModelOf(const Mesh& mesh, const std::string& name) {
  try {
    return RigidModel(mesh);
  } catch (const Error& e) {
    throw Error(e.code(), name + ": " + e.what());
  }
}

}  // namespace cdist::cli
