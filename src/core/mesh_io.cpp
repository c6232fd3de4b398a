// Reading models: PLY, OFF and OBJ with our own strict readers (ply_reader.hpp,
// off_reader.hpp, obj_reader.hpp), every other format with assimp — every mesh of the scene,
// placed by its scene-graph node, in the file's coordinates. A file is PLY or OFF by its
// first line (`ply`, `OFF`, `COFF`, ...) whatever its name, else by its extension; only
// regular files are read (a FIFO or a device would block or never end), and a file is
// opened once.
//
// What assimp 5.2 does that matters here (checked on this version):
//  - it reads into float (ai_real), so STL/DAE/glTF/... coordinates carry float precision;
//  - it keeps PLY point sets (vertices, no faces) when no post-processing runs; it refuses
//    an OFF file without faces;
//  - it reads a truncated PLY or OFF file without complaint (hence our readers), and hangs
//    eating memory on a PLY cut inside its header (hence PLY recognised by its content);
//  - its OBJ reader is float too, and lax (obj_reader.hpp lists what it gets wrong);
//  - it turns a Collada Z_UP file into Y up by rotating the root; we ask it not to, so the
//    vertices stay in the file's own axes (the unit scale of a Collada file is applied).
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>
#include <cdist/text_file.hpp>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

#include "message_text.hpp"
#include "obj_reader.hpp"
#include "off_reader.hpp"
#include "ply_reader.hpp"

namespace cdist {
namespace {

void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, bool root_transform, Mesh& out) {
  const bool skip = !root_transform && &node == scene.mRootNode;
  const aiMatrix4x4 transform = skip ? parent : parent * node.mTransformation;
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
  for (unsigned c = 0; c < node.mNumChildren; ++c) appendNode(scene, *node.mChildren[c], transform, root_transform, out);
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// How much of a file is read to choose its reader.
constexpr std::size_t kHeadBytes = 65536;

// ": Permission denied" for errno `err`, or nothing when the library did not set errno.
std::string because(int err) { return err != 0 ? std::string(": ") + std::strerror(err) : std::string(); }

// Appends to `data` what is left of `in`, up to `limit` bytes in all.
void readUpTo(std::ifstream& in, const std::string& path, std::size_t limit, std::string& data) {
  char buffer[65536];
  errno = 0;
  while (in && data.size() < limit) {
    in.read(buffer, static_cast<std::streamsize>(std::min(sizeof buffer, limit - data.size())));
    data.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw Error(ErrorCode::UnreadableFile, path + ": reading the file failed" + because(errno));
}

enum class Reader { Ply, Off, Obj, Assimp };

// The reader for a file whose first bytes are `head`: PLY and OFF by their keyword line
// whatever the extension (assimp would get a PLY named .txt or without extension, and
// accept it truncated or hang on it), every other file by its extension.
Reader chooseReader(std::string_view head, const std::string& ext) {
  if (head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);  // our readers skip a UTF-8 BOM
  if (head.substr(0, 4) == "ply\n" || head.substr(0, 5) == "ply\r\n") return Reader::Ply;
  // The OFF keyword, then a blank, a comment or the end (the counts may follow on its line).
  const std::size_t end = std::min(head.find_first_of(" \t\r\n\f\v#"), head.size());
  if (detail::isOffKeyword(head.substr(0, end))) return Reader::Off;
  if (ext == ".ply") return Reader::Ply;  // the reader says why it is not PLY
  if (ext == ".off") return Reader::Off;  // an OFF file may start with its counts
  if (ext == ".obj") return Reader::Obj;
  return Reader::Assimp;
}

Mesh loadWithAssimp(const std::string& path, bool root_transform) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // No post-processing: it would drop point sets and merge or reorder vertices.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string reason = importer.GetErrorString();
    // assimp's message may quote bytes of the file.
    reason = reason.empty() ? "assimp returned no scene" : detail::printable(reason);
    throw Error(ErrorCode::UnreadableFile, path + ": cannot read the model: " + reason);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throw Error(ErrorCode::UnreadableFile, path + ": cannot read the model: the scene is incomplete");
  Mesh mesh;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), root_transform, mesh);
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

Mesh loadMesh(const std::string& path) { return loadMesh(path, MeshLoadOptions{}); }

Mesh loadMesh(const std::string& path, const MeshLoadOptions& options) {
  const std::string ext = lowerExtension(path);
  Reader reader = Reader::Assimp;
  std::string data;
  {
    // Only a regular file: assimp opens the file by its name again, so a pipe's bytes would
    // be gone (and a FIFO without a writer blocks).
    std::ifstream in = openInputFile(path, "model file", false);
    readUpTo(in, path, kHeadBytes, data);
    if (data.empty()) throw Error(ErrorCode::UnreadableFile, path + ": cannot read the model: the file is empty");
    reader = chooseReader(data, ext);
    if (reader != Reader::Assimp) {
      std::error_code ec;
      if (const auto size = std::filesystem::file_size(path, ec); !ec) data.reserve(static_cast<std::size_t>(size));
      readUpTo(in, path, std::string::npos, data);
    }
  }
  Mesh mesh;
  if (reader == Reader::Ply) {
    mesh = detail::readPly(path, data);
  } else if (reader == Reader::Off) {
    mesh = detail::readOff(path, std::move(data));
  } else if (reader == Reader::Obj) {
    mesh = detail::readObj(path, data);
  } else {
    mesh = loadWithAssimp(path, options.root_transform);
  }
  try {
    validateMesh(mesh, path);
  } catch (const Error& e) {
    // assimp reads in single precision: a finite coordinate above 3.4e38 arrives as infinite.
    if (e.code() == ErrorCode::NonFiniteValue && reader == Reader::Assimp)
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
