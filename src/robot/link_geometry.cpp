// Point sets of URDF collision elements: box corners, circumscribing polytopes of cylinders
// and spheres, and mesh vertices read with assimp.
#include "link_geometry.hpp"

#include <cdist/error.hpp>
#include <cdist/mesh.hpp>
#include <cdist/text_file.hpp>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <array>
#include <cmath>
#include <map>

namespace cdist::robot::detail {

ElementPoints boxPoints(const Vec3& size) {
  ElementPoints out;
  const Vec3 h = 0.5 * size.cwiseAbs();
  for (int i = 0; i < 8; ++i)
    out.points.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  out.triangles = 12;
  return out;
}

ElementPoints cylinderPoints(double radius, double length) {
  // The polygon's edges are tangent to the circle: its corners lie at r / cos(π/N).
  ElementPoints out;
  const double pi = std::acos(-1.0);
  const double rc = std::abs(radius) / std::cos(pi / kCylinderSides);
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < kCylinderSides; ++i) {
      const double a = 2 * pi * i / kCylinderSides;
      out.points.emplace_back(rc * std::cos(a), rc * std::sin(a), (side ? 0.5 : -0.5) * std::abs(length));
    }
  out.triangles = 4 * kCylinderSides - 4;
  return out;
}

namespace {

// A unit geodesic sphere: the icosahedron with each triangle split in four, twice
// (162 vertices, 320 faces), and the distance of its nearest face plane to the centre.
struct Geodesic {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
  double inradius = 1.0;
};

const Geodesic& unitGeodesic() {
  static const Geodesic g = [] {
    Geodesic s;
    const double p = (1 + std::sqrt(5.0)) / 2;
    const double raw[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                               {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
    for (auto& v : raw) s.vertices.push_back(Vec3(v[0], v[1], v[2]).normalized());
    s.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int level = 0; level < 2; ++level) {
      std::map<std::pair<int, int>, int> midpoint;
      auto mid = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        auto it = midpoint.find(key);
        if (it != midpoint.end()) return it->second;
        s.vertices.push_back((s.vertices[a] + s.vertices[b]).normalized());
        return midpoint[key] = int(s.vertices.size() - 1);
      };
      std::vector<std::array<int, 3>> finer;
      for (const auto& f : s.faces) {
        const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
        finer.push_back({f[0], ab, ca});
        finer.push_back({f[1], bc, ab});
        finer.push_back({f[2], ca, bc});
        finer.push_back({ab, bc, ca});
      }
      s.faces = std::move(finer);
    }
    for (const auto& f : s.faces) {
      const Vec3 n = (s.vertices[f[1]] - s.vertices[f[0]]).cross(s.vertices[f[2]] - s.vertices[f[0]]).normalized();
      s.inradius = std::min(s.inradius, std::abs(n.dot(s.vertices[f[0]])));
    }
    return s;
  }();
  return g;
}

}  // namespace

ElementPoints spherePoints(double radius) {
  // Scaling the inscribed geodesic by r / inradius puts every face outside the sphere.
  const Geodesic& g = unitGeodesic();
  ElementPoints out;
  const double scale = std::abs(radius) / g.inradius;
  for (const auto& v : g.vertices) out.points.push_back(scale * v);
  out.triangles = g.faces.size();
  return out;
}

double sphereModelExcess() { return 1.0 / unitGeodesic().inradius; }

namespace {

// Appends the meshes of `node` and its descendants; the node's own transform is applied
// unless it is the scene root (ROS geometric_shapes resets the root's transform).
void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const Vec3& scale,
                ElementPoints& out) {
  const aiMatrix4x4 transform = &node == scene.mRootNode ? parent : parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const auto first = static_cast<std::uint32_t>(out.points.size());
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = transform * mesh.mVertices[i];
      out.points.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) continue;
      out.triangles += face.mNumIndices - 2;
      for (unsigned i = 2; i < face.mNumIndices; ++i)  // a polygon as a fan of triangles
        out.faces.push_back({first + face.mIndices[0], first + face.mIndices[i - 1], first + face.mIndices[i]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) appendNode(scene, *node.mChildren[c], transform, scale, out);
}

}  // namespace

ElementPoints loadMeshPoints(const std::string& path, const Vec3& scale) {
  openInputFile(path, "mesh file", false);  // the clear error first; assimp opens it by name (a regular file)
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw Error(ErrorCode::UnreadableFile, path + ": cannot read the mesh: " + importer.GetErrorString());
  ElementPoints out;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, out);
  validateMesh(Mesh{out.points, {}}, path);
  return out;
}

}  // namespace cdist::robot::detail
