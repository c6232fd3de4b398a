// Reading models: PLY and OFF with our own strict readers (ply_reader.hpp, off_reader.hpp),
// every other format with assimp — every mesh of the scene, placed by its scene-graph node,
// in the file's coordinates.
//
// What assimp 5.2 does that matters here (checked on this version):
//  - it reads into float (ai_real), so OBJ/STL/DAE/... coordinates carry float precision;
//  - it keeps PLY and OBJ point sets (vertices, no faces) when no post-processing runs, and
//    drops OBJ vertices that no face uses; it refuses an OFF file without faces;
//  - it reads a truncated PLY or OFF file without complaint (hence our readers) and a file
//    of garbage bytes named .obj as an empty scene (hence the text check below);
//  - it turns a Collada Z_UP file into Y up by rotating the root; we ask it not to, so the
//    vertices stay in the file's own axes (the unit scale of a Collada file is applied).
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "off_reader.hpp"
#include "ply_reader.hpp"

namespace cdist {
namespace {

void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, Mesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = transform * mesh.mVertices[i];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      // Polygons are fanned; points and lines add vertices only.
      for (unsigned j = 2; j < face.mNumIndices; ++j)
        out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[j - 1], base + face.mIndices[j]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) appendNode(scene, *node.mChildren[c], transform, out);
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// A text format (OBJ) holding a NUL or other non-text control byte in its first 64 KiB
// is not that format; assimp's OBJ reader would silently skip such lines.
void requireText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char buffer[65536];
  in.read(buffer, sizeof buffer);
  const auto n = static_cast<std::size_t>(in.gcount());
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(buffer[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v')
      throw Error(ErrorCode::UnreadableFile, path + ": cannot read the model: byte " + std::to_string(i) +
                                                 " is binary data, but the format is text");
  }
}

Mesh loadWithAssimp(const std::string& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // No post-processing: it would drop point sets and merge or reorder vertices.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "assimp returned no scene";
    throw Error(ErrorCode::UnreadableFile, path + ": cannot read the model: " + reason);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throw Error(ErrorCode::UnreadableFile, path + ": cannot read the model: the scene is incomplete");
  Mesh mesh;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
  return mesh;
}

}  // namespace

void validateMesh(const Mesh& mesh, const std::string& what) {
  if (mesh.vertices.empty()) throw Error(ErrorCode::EmptyModel, what + ": the model has no vertices");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw Error(ErrorCode::NonFiniteValue,
                  what + ": vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
  const auto n = mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (auto index : mesh.triangles[f])
      if (index >= n)
        throw Error(ErrorCode::InvalidArgument, what + ": triangle " + std::to_string(f) + " refers to vertex " +
                                                    std::to_string(index) + " of " + std::to_string(n));
}

Mesh loadMesh(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorCode::FileNotFound, path + ": is a folder, not a model file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw Error(ErrorCode::FileNotFound, path + ": cannot open the file (does it exist?)");
    if (probe.peek() == std::ifstream::traits_type::eof())
      throw Error(ErrorCode::UnreadableFile, path + ": cannot read the model: the file is empty");
  }
  const std::string ext = lowerExtension(path);
  Mesh mesh;
  if (ext == ".ply") {
    mesh = detail::readPly(path);
  } else if (ext == ".off") {
    mesh = detail::readOff(path);
  } else {
    if (ext == ".obj") requireText(path);
    mesh = loadWithAssimp(path);
  }
  try {
    validateMesh(mesh, path);
  } catch (const Error& e) {
    // assimp reads in single precision: a finite coordinate above 3.4e38 arrives as infinite.
    if (e.code() == ErrorCode::NonFiniteValue && ext != ".ply" && ext != ".off")
      throw Error(e.code(), std::string(e.what()) + " (this format is read in single precision: coordinates beyond "
                                                    "±3.4e38 are infinite)");
    throw;
  }
  return mesh;
}

double modelSize(const std::vector<Vec3>& points) {
  if (points.empty()) return 0.0;
  Vec3 lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace cdist
