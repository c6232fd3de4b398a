// Mesh input (cdist::loadMesh): every project model loads with the counts meshes/README.md
// states; scenes are merged in file coordinates (node transforms applied, nothing else);
// point sets (PLY and OBJ with no faces) are accepted; PLY is read exactly (double, any
// endianness, extra properties and elements skipped); PLY and OFF are recognised by their
// content; and each way a file can be bad gives one typed cdist::Error whose message names
// the file (and no raw bytes of it), without hanging.
#include <gtest/gtest.h>

#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "support/mesh_paths.hpp"

namespace cdist {
namespace {

namespace fs = std::filesystem;
using testing::findRealMesh;
using testing::missingMeshMessage;
using testing::projectMesh;

// A fresh folder for bad files, removed afterwards. A bad file must not hang the reader: a
// test still running after 60 s is killed (SIGALRM) instead of blocking the suite.
class MeshIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cdist_mesh_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ::alarm(60);
  }
  void TearDown() override {
    ::alarm(0);
    fs::remove_all(dir_);
  }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  fs::path dir_;
};

// Loading `path` throws a cdist::Error of `code` whose message names the file and contains
// `fragment`.
void expectError(const std::string& path, ErrorCode code, const std::string& fragment) {
  try {
    loadMesh(path);
    ADD_FAILURE() << path << ": loaded, expected error " << toString(code);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "message does not name the file: " << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "expected '" << fragment << "' in: " << e.what();
  }
}

// The message of the error loading `path` throws ("" and a failure if it loads).
std::string errorMessage(const std::string& path) {
  try {
    loadMesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << ": loaded, expected an error";
  return "";
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Counts {
  const char* file;
  std::size_t vertices;
  std::size_t triangles;
};

// What loadMesh returns for each project model. assimp gives each STL/DAE face corner its own
// vertex (cube.stl: 12 triangles -> 36 vertices); our PLY, OFF and OBJ readers keep shared
// vertices.
TEST(MeshIo, ProjectModelsLoadWithTheirCounts) {
  const Counts models[] = {
      {"tetrahedron.obj", 4, 4},      {"cube.off", 8, 12},        {"cube.stl", 36, 12},
      {"flat_square.obj", 25, 32},    {"segment.obj", 11, 0},     {"point.ply", 1, 0},
      {"repeated_point.obj", 256, 0}, {"duplicates.ply", 400, 0}, {"torus_knot.ply", 3072, 6144},
      {"cloud.ply", 500, 0},          {"cloud.obj", 300, 0},      {"multi_object.obj", 12, 16},
      {"scene.dae", 60, 20},          {"scene.gltf", 16, 20},     {"far_knot.obj", 576, 1152},
  };
  for (const auto& m : models) {
    SCOPED_TRACE(m.file);
    const Mesh mesh = loadMesh(projectMesh(m.file));
    EXPECT_EQ(mesh.vertices.size(), m.vertices);
    EXPECT_EQ(mesh.triangles.size(), m.triangles);
  }
}

// The scene files place the unit tetrahedron by node A (translate (10,0,0)) and by node C
// (child of B, translate (1,0,0) in B's frame), and the unit cube by node B (rotate 90° about
// z, then translate (0,5,0)). The merged vertices must be exactly these points.
std::vector<Vec3> expectedScenePoints() {
  const Vec3 tetra[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  auto b = [](const Vec3& p) -> Vec3 { return Vec3(-p.y(), p.x(), p.z()) + Vec3(0, 5, 0); };
  std::vector<Vec3> out;
  for (const auto& p : tetra) out.push_back(p + Vec3(10, 0, 0));
  for (const auto& p : tetra) out.push_back(b(p + Vec3(1, 0, 0)));
  for (int i = 0; i < 8; ++i) out.push_back(b(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)));
  return out;
}

void expectSamePointSet(const std::vector<Vec3>& got, const std::vector<Vec3>& want) {
  auto near = [](const Vec3& a, const Vec3& b) { return (a - b).norm() < 1e-6; };
  for (const auto& p : got)
    EXPECT_TRUE(std::any_of(want.begin(), want.end(), [&](const Vec3& q) { return near(p, q); }))
        << "unexpected vertex " << p.transpose();
  for (const auto& q : want)
    EXPECT_TRUE(std::any_of(got.begin(), got.end(), [&](const Vec3& p) { return near(p, q); }))
        << "missing vertex " << q.transpose();
}

TEST(MeshIo, ColladaSceneIsMergedInFileCoordinates) {
  expectSamePointSet(loadMesh(projectMesh("scene.dae")).vertices, expectedScenePoints());
}

TEST(MeshIo, GltfSceneIsMergedInFileCoordinates) {
  expectSamePointSet(loadMesh(projectMesh("scene.gltf")).vertices, expectedScenePoints());
}

TEST(MeshIo, MultiObjectObjKeepsEveryObject) {
  std::vector<Vec3> want = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 8; ++i) want.emplace_back(3 + (i & 1), 0.5 + ((i >> 1) & 1), -2 + ((i >> 2) & 1));
  expectSamePointSet(loadMesh(projectMesh("multi_object.obj")).vertices, want);
}

TEST(MeshIo, TrianglesIndexTheirOwnSubMesh) {
  // In the merged scene every triangle of a tetrahedron has its 3 corners within one
  // tetrahedron placement (indices were offset per sub-mesh).
  const Mesh mesh = loadMesh(projectMesh("scene.gltf"));
  for (const auto& t : mesh.triangles) {
    const double span = std::max({(mesh.vertices[t[0]] - mesh.vertices[t[1]]).norm(),
                                  (mesh.vertices[t[1]] - mesh.vertices[t[2]]).norm(),
                                  (mesh.vertices[t[0]] - mesh.vertices[t[2]]).norm()});
    EXPECT_LE(span, std::sqrt(3.0) + 1e-9);
  }
}

TEST(MeshIo, PointSetsKeepTheirCoordinates) {
  const Mesh point = loadMesh(projectMesh("point.ply"));
  ASSERT_EQ(point.vertices.size(), 1u);
  EXPECT_EQ(point.vertices[0], Vec3(0.25, -1.5, 3));
  const Mesh cloud = loadMesh(projectMesh("cloud.ply"));
  for (const auto& p : cloud.vertices) EXPECT_LE(p.norm(), 1.0);
  const Mesh ellipsoid = loadMesh(projectMesh("cloud.obj"));
  for (const auto& p : ellipsoid.vertices) {
    const Vec3 r = p - Vec3(1, 2, 3);
    EXPECT_LE(std::pow(r.x() / 3, 2) + std::pow(r.y(), 2) + std::pow(r.z() / 0.5, 2), 1 + 1e-5);
  }
}

TEST(MeshIo, FarModelIsReadExactly) {
  // Every coordinate of far_knot.obj is a multiple of 1/8 (exact in float32).
  const Mesh mesh = loadMesh(projectMesh("far_knot.obj"));
  for (const auto& p : mesh.vertices)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(p[c] * 8, std::round(p[c] * 8));
  EXPECT_GT(mesh.vertices[0].x(), 1e6);
  EXPECT_LT(modelSize(mesh.vertices), 10.0);
}

TEST_F(MeshIoTest, PlyReaderHandlesTypesEndiannessExtraPropertiesAndPolygons) {
  // Big-endian binary: a double/float/int mix, an extra property before x, a colour list,
  // an extra element between vertex and face, a quad (fanned) and a 2-index face (no triangle).
  std::string header =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment test\r\nelement vertex 4\r\nproperty uchar flag\r\n"
      "property double x\r\nproperty float y\r\nproperty int z\r\nproperty list uchar float extra\r\n"
      "element edge 1\r\nproperty int a\r\nproperty int b\r\n"
      "element face 2\r\nproperty list int uint vertex_index\r\nend_header\r\n";
  std::string body;
  auto big = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = n; i-- > 0;) body.push_back(static_cast<char>(b[i]));
  };
  const double xs[] = {0.1, 1e6 + 0.123456789, -2.5, 3};
  const float ys[] = {1.5f, -0.25f, 8, 0};
  const std::int32_t zs[] = {-7, 0, 1, 2};
  for (int i = 0; i < 4; ++i) {
    body.push_back('\1');
    big(&xs[i], 8), big(&ys[i], 4), big(&zs[i], 4);
    body.push_back('\2');
    const float e[] = {9, 9};
    big(&e[0], 4), big(&e[1], 4);
  }
  const std::int32_t edge[] = {0, 1};
  big(&edge[0], 4), big(&edge[1], 4);
  const std::int32_t four = 4, two = 2;
  const std::uint32_t quad[] = {0, 1, 2, 3}, line[] = {1, 3};
  big(&four, 4);
  for (auto q : quad) big(&q, 4);
  big(&two, 4);
  for (auto q : line) big(&q, 4);
  const Mesh mesh = loadMesh(write("mixed.ply", header + body));
  ASSERT_EQ(mesh.vertices.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(mesh.vertices[i], Vec3(xs[i], ys[i], zs[i]));
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(mesh.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
}

TEST_F(MeshIoTest, AsciiPlyIsReadInDoublePrecision) {
  const Mesh mesh = loadMesh(write("precise.ply",
                                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                                   "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                   "end_header\n1000000.000000001 2 3\n+1e-300 -0 4.5\n7 8 9\n3 0 1 2\n"));
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.vertices[0].x(), 1000000.000000001);
  EXPECT_EQ(mesh.vertices[1].x(), 1e-300);
  EXPECT_EQ(mesh.triangles.size(), 1u);
}

TEST_F(MeshIoTest, MissingFileAndFolder) {
  expectError((dir_ / "no_such_model.obj").string(), ErrorCode::FileNotFound, "cannot open");
  expectError((dir_ / "no_such_model.ply").string(), ErrorCode::FileNotFound, "cannot open");
  expectError(dir_.string(), ErrorCode::FileNotFound, "is a directory (the model file must be a file)");
}

TEST_F(MeshIoTest, EmptyFiles) {
  for (const char* name : {"empty.obj", "empty.ply", "empty.stl", "empty.off", "empty.dae"})
    expectError(write(name, ""), ErrorCode::UnreadableFile, "empty");
}

TEST_F(MeshIoTest, GarbageBytes) {
  std::string garbage;
  std::uint32_t state = 12345;
  for (int i = 0; i < 4096; ++i) {
    state = state * 1664525u + 1013904223u;
    garbage.push_back(static_cast<char>(state >> 24));
  }
  for (const char* name : {"garbage.ply", "garbage.obj", "garbage.stl", "garbage.off", "garbage.dae", "garbage.gltf"})
    expectError(write(name, garbage), ErrorCode::UnreadableFile, "");
}

TEST_F(MeshIoTest, UnknownExtension) {
  expectError(write("model.xyzq", "v 0 0 0\n"), ErrorCode::UnreadableFile, "cannot read");
}

TEST_F(MeshIoTest, TruncatedPly) {
  const std::string torus = readBytes(projectMesh("torus_knot.ply"));
  ASSERT_GT(torus.size(), 10000u);
  expectError(write("cut_in_vertices.ply", torus.substr(0, 3000)), ErrorCode::UnreadableFile, "truncated");
  expectError(write("cut_in_faces.ply", torus.substr(0, torus.size() - 5)), ErrorCode::UnreadableFile, "truncated");
  expectError(write("cut_in_header.ply", torus.substr(0, 60)), ErrorCode::UnreadableFile, "end_header");
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n";
  expectError(write("cut_ascii.ply", ascii), ErrorCode::UnreadableFile, "truncated");
  expectError(write("short_line.ply", ascii + "0 1\n3 0 1 2\n"), ErrorCode::UnreadableFile, "line 12");
}

TEST_F(MeshIoTest, MalformedPly) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  expectError(write("bad_index.ply", head + "3 0 1 7\n"), ErrorCode::UnreadableFile, "vertex 7");
  expectError(write("negative_index.ply", head + "3 0 -1 2\n"), ErrorCode::UnreadableFile, "index");
  expectError(write("trailing.ply", head + "3 0 1 2\n4 5 6\n"), ErrorCode::UnreadableFile, "after the last element");
  expectError(write("word.ply", head + "3 0 one 2\n"), ErrorCode::UnreadableFile, "'one' is not a number");
  // ASCII values must be of their declared type (a uchar of 300 or 1.5 was taken as it was).
  expectError(write("uchar_count.ply", head + "300 0 1 2\n"), ErrorCode::UnreadableFile,
              "line 13 ('face' 0): '300' is not a value of type uchar (the length of list 'vertex_indices')");
  expectError(write("half_index.ply", head + "3 0 1.5 2\n"), ErrorCode::UnreadableFile, "'1.5' is not a value of type int");
  expectError(write("big_colour.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nend_header\n0 0 0 256\n"),
              ErrorCode::UnreadableFile, "'256' is not a value of type uchar (property 'red')");
  expectError(write("no_z.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "end_header\n0 0\n"),
              ErrorCode::UnreadableFile, "x, y, z");
  expectError(write("bad_format.ply", "ply\nformat ebcdic 1.0\nend_header\n"), ErrorCode::UnreadableFile, "ebcdic");
  expectError(write("bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
              ErrorCode::UnreadableFile, "line 4");
  // A binary file whose header promises fewer vertices than it holds.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  binary += std::string(24, '\0');
  expectError(write("extra_bytes.ply", binary), ErrorCode::UnreadableFile, "12 bytes after");
  // A header that claims 10^15 vertices must not make the reader allocate for them.
  expectError(write("huge_count.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000000\n"
                    "property float x\nproperty float y\nproperty float z\nend_header\n" +
                        std::string(24, '\0')),
              ErrorCode::UnreadableFile, "truncated");
}

TEST_F(MeshIoTest, OffVariantsAndPointSets) {
  // Counts on the keyword line, comments, colours after the coordinates and the indices.
  const Mesh coff = loadMesh(write("colour.off",
                                   "COFF 4 1 0 # counts here\n# a comment line\n\n"
                                   "0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0.5 0 0 1 1\n"
                                   "1e6 0.000000001 -2 1 1 1 1\n4 0 1 2 3 255 0 0\n"));
  ASSERT_EQ(coff.vertices.size(), 4u);
  EXPECT_EQ(coff.vertices[3], Vec3(1e6, 1e-9, -2));
  EXPECT_EQ(coff.triangles.size(), 2u);
  // No keyword, and a point set (F = 0), which assimp refuses.
  const Mesh points = loadMesh(write("points.off", "3 0 0\n0 0 0\n1 2 3\n4 5 6\n"));
  EXPECT_EQ(points.vertices.size(), 3u);
  EXPECT_TRUE(points.triangles.empty());
  expectError(write("four.off", "4OFF\n1 0 0\n0 0 0 0\n"), ErrorCode::UnreadableFile, "4OFF");
  expectError(write("binary.off", "OFF BINARY\n"), ErrorCode::UnreadableFile, "binary");
  expectError(write("counts.off", "OFF\n3 x 0\n"), ErrorCode::UnreadableFile, "line 2");
}

TEST_F(MeshIoTest, TruncatedAndMalformedOff) {
  // assimp reads these without complaint; ours names the line.
  const std::string hand_like = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";
  EXPECT_EQ(loadMesh(write("whole.off", hand_like)).triangles.size(), 2u);
  expectError(write("cut_vertices.off", hand_like.substr(0, 20)), ErrorCode::UnreadableFile, "truncated");
  expectError(write("cut_faces.off", hand_like.substr(0, hand_like.size() - 8)), ErrorCode::UnreadableFile,
              "truncated");
  expectError(write("bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), ErrorCode::UnreadableFile,
              "line 6 (face 0): refers to vertex 3");
  expectError(write("short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"), ErrorCode::UnreadableFile,
              "3 indices for a face of 4");
  expectError(write("short_vertex.off", "OFF\n2 0 0\n0 0 0\n1 0\n"), ErrorCode::UnreadableFile, "line 4");
  expectError(write("word.off", "OFF\n1 0 0\n0 zero 0\n"), ErrorCode::UnreadableFile, "'zero' is not a number");
  expectError(write("nan.off", "OFF\n2 0 0\n0 0 0\n0 nan 0\n"), ErrorCode::NonFiniteValue, "vertex 1");
  const std::string hand = findRealMesh("hand.off");
  if (!hand.empty()) {
    const std::string bytes = readBytes(hand);
    expectError(write("hand_cut.off", bytes.substr(0, bytes.size() / 2)), ErrorCode::UnreadableFile, "truncated");
  }
}

TEST_F(MeshIoTest, EmptyModels) {
  expectError(write("comments.obj", "# nothing but a comment\n"), ErrorCode::EmptyModel, "no vertices");
  expectError(write("zero.ply",
                    "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n"),
              ErrorCode::EmptyModel, "no vertices");
  expectError(write("no_vertex_element.ply", "ply\nformat ascii 1.0\nend_header\n"), ErrorCode::EmptyModel, "vertex");
}

TEST_F(MeshIoTest, NonFiniteCoordinates) {
  const std::string tri = "f 1 2 3\n";
  expectError(write("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\n" + tri), ErrorCode::NonFiniteValue, "vertex 0");
  expectError(write("inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\n" + tri), ErrorCode::NonFiniteValue, "vertex 1");
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\nend_header\n0 0 0\n";
  expectError(write("nan.ply", ply + "0 nan 0\n"), ErrorCode::NonFiniteValue, "vertex 1");
  expectError(write("inf.ply", ply + "-inf 0 0\n"), ErrorCode::NonFiniteValue, "vertex 1");
  expectError(write("overflow.ply", ply + "0 0 1e999\n"), ErrorCode::NonFiniteValue, "vertex 1");
  // Binary float NaN.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  const float values[3] = {0, std::numeric_limits<float>::quiet_NaN(), 0};
  binary.append(reinterpret_cast<const char*>(values), sizeof values);
  expectError(write("nan_binary.ply", binary), ErrorCode::NonFiniteValue, "vertex 0");
  // An ASCII STL with an infinite coordinate.
  expectError(write("inf.stl",
                    "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                    "vertex 0 1e999 0\nendloop\nendfacet\nendsolid s\n"),
              ErrorCode::NonFiniteValue, "vertex 2");
}

TEST_F(MeshIoTest, ByteOrderMarkIsSkipped) {
  // A UTF-8 byte-order mark before the keyword (as Windows editors write it) used to make
  // the file "not a PLY file" or an unsupported OFF variant.
  const std::string bom = "\xEF\xBB\xBF";
  const Mesh off = loadMesh(write("bom.off", bom + "OFF\r\n2 0 0\r\n1 2 3\r\n4 5 6\r\n"));
  ASSERT_EQ(off.vertices.size(), 2u);
  EXPECT_EQ(off.vertices[1], Vec3(4, 5, 6));
  const Mesh ply = loadMesh(write("bom.ply", bom + "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\n"
                                                   "property double y\nproperty double z\nend_header\n7 8 9\n"));
  ASSERT_EQ(ply.vertices.size(), 1u);
  EXPECT_EQ(ply.vertices[0], Vec3(7, 8, 9));
  // Only at the start of the file.
  expectError(write("late.off", "OFF\n" + bom + "1 0 0\n0 0 0\n"), ErrorCode::UnreadableFile, "line 2");
}

TEST_F(MeshIoTest, SinglePrecisionOverflowIsExplained) {
  // 1e39 is a finite number in the file, but assimp reads STL in float: say so.
  expectError(write("big.stl",
                    "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e39 0 0\n"
                    "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n"),
              ErrorCode::NonFiniteValue, "single precision");
  // The double-precision readers keep it.
  EXPECT_EQ(loadMesh(write("big.off", "OFF\n1 0 0\n1e39 0 0\n")).vertices[0].x(), 1e39);
  EXPECT_EQ(loadMesh(write("big.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n")).vertices[1].x(), 1e39);
}

TEST_F(MeshIoTest, PlusThenSignIsNotANumber) {
  // "+-1" used to read as -1 (the '+' skipped, then from_chars took "-1").
  expectError(write("pm.off", "OFF\n1 0 0\n+-1 0 0\n"), ErrorCode::UnreadableFile, "line 3");
  expectError(write("pm.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                              "property float z\nend_header\n0 ++1 0\n"),
              ErrorCode::UnreadableFile, "'++1'");
  EXPECT_EQ(loadMesh(write("plus.off", "OFF\n1 0 0\n+1 -2 +3e+0\n")).vertices[0], Vec3(1, -2, 3));
}

TEST_F(MeshIoTest, PropertylessElementsAreSkipped) {
  // An element without properties holds no data; with a count of 2^64 - 1 the ASCII reader
  // wanted that many lines and the binary one counted through them (forever).
  const std::string junk = "element junk 18446744073709551615\n";
  const std::string xyz = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  EXPECT_EQ(loadMesh(write("ascii.ply", "ply\nformat ascii 1.0\n" + junk + xyz + "end_header\n1 2 3\n")).vertices[0],
            Vec3(1, 2, 3));
  const float values[3] = {1, 2, 3};
  const std::string data(reinterpret_cast<const char*>(values), sizeof values);
  const std::string binary = "ply\nformat binary_little_endian 1.0\n" + xyz + junk;
  EXPECT_EQ(loadMesh(write("binary.ply", binary + "end_header\n" + data)).vertices[0], Vec3(1, 2, 3));
  // With a property, the elements must fit in the bytes left.
  expectError(write("junk_bytes.ply", binary + "property uchar a\nend_header\n" + data), ErrorCode::UnreadableFile,
              "18446744073709551615 'junk' elements of at least 1 byte each, but the file has 0 bytes left");
}

TEST_F(MeshIoTest, FifosAndDevicesAreRefusedBeforeOpening) {
  // Opening a FIFO blocks until a writer comes (and loadMesh opened it twice); /dev/zero
  // never ends.
  const std::string fifo = (dir_ / "pipe.ply").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  expectError(fifo, ErrorCode::FileNotFound, "not a regular file (a FIFO)");
  if (fs::exists("/dev/zero")) {
    fs::create_symlink("/dev/zero", dir_ / "zero.ply");
    expectError((dir_ / "zero.ply").string(), ErrorCode::FileNotFound, "not a regular file (a character device)");
  }
}

TEST_F(MeshIoTest, PlyAndOffAreRecognisedByTheirContent) {
  // Whatever the name: assimp read a truncated PLY named without .ply, and hung on one cut
  // inside its header.
  const std::string ply =
      "ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nend_header\r\n0 0 0\r\n";
  EXPECT_EQ(loadMesh(write("whole.txt", ply + "1 2 3\r\n")).vertices.size(), 2u);
  expectError(write("cut_data", ply), ErrorCode::UnreadableFile, "truncated");
  EXPECT_EQ(loadMesh(write("model.obj", "COFF 1 0 0\n1 2 3 0 0 0 1\n")).vertices[0], Vec3(1, 2, 3));
  expectError(write("cut.stl", "OFF\n2 0 0\n0 0 0\n"), ErrorCode::UnreadableFile, "truncated");
  expectError(write("cut_header", ply.substr(0, 40)), ErrorCode::UnreadableFile, "end_header");
}

TEST_F(MeshIoTest, OffCountsSmallerThanTheData) {
  // A vertex line used to be read as a face of 0 vertices, and the real faces ignored.
  expectError(write("few_vertices.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 5\n3 0 1 2\n3 0 1 3\n"),
              ErrorCode::UnreadableFile, "line 6 (face 0): a face of 0 vertices");
  expectError(write("two_vertices.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), ErrorCode::UnreadableFile,
              "line 6 (face 0): a face of 2 vertices");
  expectError(write("few_faces.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 5\n3 0 1 2\n3 0 1 3\n"),
              ErrorCode::UnreadableFile, "line 8: data after the 1 face the header declares");
  expectError(write("few_points.off", "OFF\n1 0 0\n0 0 0\n1 0 0\n"), ErrorCode::UnreadableFile,
              "line 4: data after the 1 vertex and no faces the header declares");
  // Blank lines and comments may follow.
  EXPECT_EQ(loadMesh(write("tail.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n# end\n \n")).triangles.size(), 1u);
}

TEST_F(MeshIoTest, OpenFailuresSayWhy) {
  const std::string file = write("a.ply", "ply\n");
  expectError(file + "/model.ply", ErrorCode::FileNotFound, "cannot open the model file: Not a directory");
  expectError((dir_ / "missing.obj").string(), ErrorCode::FileNotFound, "cannot open the model file: No such file");
  // Without read permission (root reads anyway: then there is nothing to check).
  fs::permissions(file, fs::perms::none);
  if (::access(file.c_str(), R_OK) != 0)
    expectError(file, ErrorCode::FileNotFound, "cannot open the model file: Permission denied");
  expectError("", ErrorCode::FileNotFound, "empty file name");
}

TEST_F(MeshIoTest, FileBytesInMessagesAreEscaped) {
  // An ANSI escape sequence in a bad number must not reach the terminal raw.
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n0 0 1\x1b[31mRED\x1b[0m\n";
  std::string message = errorMessage(write("ansi.ply", ply));
  EXPECT_NE(message.find("line 8 ('vertex' 0): '1\\x1b[31mRED\\x1b[0m' is not a number"), std::string::npos) << message;
  EXPECT_EQ(message.find('\x1b'), std::string::npos) << message;
  message = errorMessage(write("ansi.off", "\x1b]0;title\x07OFF\n"));
  EXPECT_NE(message.find("'\\x1b]0;title\\x07OFF'"), std::string::npos) << message;
  // A long word is cut.
  message = errorMessage(write("long.off", "OFF\n1 0 0\n0 0 " + std::string(100000, 'x') + "\n"));
  EXPECT_NE(message.find("...' (100000 bytes)"), std::string::npos) << message;
  EXPECT_LT(message.size(), 300u);
}

TEST_F(MeshIoTest, PlyVersionAndDuplicateProperties) {
  const std::string xyz = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  expectError(write("v2.ply", "ply\nformat ascii 2.0\n" + xyz + "end_header\n1 2 3\n"), ErrorCode::UnreadableFile,
              "line 2: PLY version '2.0' is not supported");
  expectError(write("twice.ply", "ply\nformat ascii 1.0\n" + xyz + "property float x\nend_header\n1 2 3 4\n"),
              ErrorCode::UnreadableFile, "line 7: property 'x' is declared twice in element 'vertex'");
  expectError(write("two_formats.ply", "ply\nformat ascii 1.0\nformat binary_little_endian 1.0\n" + xyz + "end_header\n1 2 3\n"),
              ErrorCode::UnreadableFile, "line 3: a second 'format' line");
  expectError(write("two_vertex.ply", "ply\nformat ascii 1.0\n" + xyz + xyz + "end_header\n1 2 3\n4 5 6\n"),
              ErrorCode::UnreadableFile, "line 7: a second 'vertex' element");
  // The same name in two elements is fine.
  EXPECT_EQ(loadMesh(write("two_x.ply", "ply\nformat ascii 1.0\n" + xyz +
                                            "element extra 1\nproperty float x\nend_header\n1 2 3\n4\n"))
                .vertices.size(),
            1u);
}

TEST_F(MeshIoTest, ObjIsReadInDoublePrecisionWithSharedVertices) {
  // assimp read OBJ in float: a unit model 1e6 from the origin came out on a 0.0625 grid.
  const Mesh far = loadMesh(write("far.obj",
                                  "v 1000000.1 2000000.2 -3000000.3\nv 1000001.1 2000000.2 -3000000.3\n"
                                  "v 1000000.1 2000001.2 -3000000.3\nv 1000000.1 2000000.2 -2999999.3\n"
                                  "f 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"));
  ASSERT_EQ(far.vertices.size(), 4u);
  EXPECT_EQ(far.vertices[0], Vec3(1000000.1, 2000000.2, -3000000.3));
  EXPECT_EQ(far.vertices[3], Vec3(1000000.1, 2000000.2, -2999999.3));
  ASSERT_EQ(far.triangles.size(), 4u);
  EXPECT_EQ(far.triangles[3], (std::array<std::uint32_t, 3>{1, 2, 3}));
}

TEST_F(MeshIoTest, ObjStatementsAndCorners) {
  // Every corner form, negative indices, a quad (fanned), w, colours, a continued line,
  // comments after values, CRLF, and the statements without geometry.
  const Mesh mesh = loadMesh(write("forms.obj",
                                   "mtllib none.mtl\r\no thing\r\ng a b\r\ns off\r\nusemtl m\r\n"
                                   "v 0 0 0 # origin\r\nv 2 0 0 2\r\nv 0 1 \\\r\n 0\r\nv 1 1 0 0.5 0.5 0.5\r\n"
                                   "vt 0 0\r\nvn nan nan nan\r\nvp 0.5\r\n"
                                   "f 1/1/1 2/1/1 -2//1\r\nf 1/1 2 3 4\r\n"));
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.vertices[1], Vec3(1, 0, 0));  // x/w
  EXPECT_EQ(mesh.vertices[2], Vec3(0, 1, 0));  // continued over two lines
  EXPECT_EQ(mesh.vertices[3], Vec3(1, 1, 0));  // colour ignored
  ASSERT_EQ(mesh.triangles.size(), 3u);
  EXPECT_EQ(mesh.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(mesh.triangles[2], (std::array<std::uint32_t, 3>{0, 2, 3}));
}

TEST_F(MeshIoTest, ObjKeepsTheVerticesItsElementsUse) {
  // As assimp does: with elements, unused vertices are dropped (file order kept); lines and
  // points keep theirs; without elements the file is a point set.
  const Mesh used = loadMesh(write("used.obj", "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 7 7 7\n"
                                               "f 2 3 4\nl 5 2\n"));
  EXPECT_EQ(used.vertices, (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}));
  ASSERT_EQ(used.triangles.size(), 1u);
  EXPECT_EQ(used.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  const Mesh points = loadMesh(write("points.obj", "v 1 2 3\nv 4 5 6\np 2\n"));
  EXPECT_EQ(points.vertices, (std::vector<Vec3>{{4, 5, 6}}));
  EXPECT_EQ(loadMesh(write("cloud.obj", "v 1 2 3\nv 4 5 6\n")).vertices.size(), 2u);
}

TEST_F(MeshIoTest, MalformedObj) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::pair<const char*, const char*> bad[] = {
      // assimp read these as 0, as 1.5, as a face, or refused a valid line with a comment.
      {"v 0x10 0 0\n", "line 1: '0x10' is not a number"},
      {"v 1,5 0 0\n", "line 1: '1,5' is not a number"},
      {"foo bar\n", "line 1: 'foo' is not an OBJ statement"},
      {"v1.0 2 3\n", "line 1: 'v1.0' is not an OBJ statement"},
      {"v 1 2\n", "line 1: a vertex of 2 numbers"},
      {"v 1 2 3 4 5\n", "line 1: a vertex of 5 numbers"},
      {"f 1 2 3\n", "line 1: corner '1' refers to vertex 1, but 0 vertices are defined before it"},
      {"v 0 0 0\nf 1 1 2\n", "line 2: corner '2' refers to vertex 2, but 1 vertex is defined before it"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4: corner '0' refers to vertex 0"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", "line 4: corner '-4' refers to vertex -4"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "line 4: a face of 2 vertices (it needs 3)"},
      {"v 0 0 0\nl 1\n", "line 2: a line of 1 vertices (it needs 2)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2 3\n", "line 4: '1/' is not a corner"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x/1 2 3\n", "line 4: '1/x/1' is not a corner"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n", "line 4: '1/1/1/1' is not a corner"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf a 2 3\n", "line 4: 'a' is not a corner"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\x01\n", "line 5: binary data (byte \\x01)"},
  };
  for (const auto& [text, fragment] : bad) {
    SCOPED_TRACE(text);
    expectError(write("bad.obj", text), ErrorCode::UnreadableFile, fragment);
  }
  expectError(write("w0.obj", tri + "v 1 1 1 0\n"), ErrorCode::NonFiniteValue, "line 4: vertex 3 has weight w = 0");
  expectError(write("big.obj", tri + "v 1e999 0 0\n"), ErrorCode::NonFiniteValue, "line 4: vertex 3 has a NaN");
}

TEST_F(MeshIoTest, ObjLineEndsCommentsAndWeights) {
  // A lone CR ends a line (it was a blank: the comment and the `g` swallowed the vertex).
  for (const char* text : {"v 0 0 0\rv 1 0 0\r# c\rv 0 1 0\rf 1 2 3\r", "v 0 0 0\r\nv 1 0 0\ng grp\rv 0 1 0\nf 1 2 3\n"}) {
    const Mesh mesh = loadMesh(write("cr.obj", text));
    ASSERT_EQ(mesh.vertices.size(), 3u) << text;
    EXPECT_EQ(mesh.vertices[2], Vec3(0, 1, 0));
  }
  // A '\' in a comment does not continue the line ("# C:\dir\" swallowed the next vertex).
  EXPECT_EQ(loadMesh(write("bs.obj", "v 0 0 0 # C:\\dir\\\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).vertices.size(), 3u);
  expectError(write("winf.obj", "v 1 2 3 inf\n"), ErrorCode::NonFiniteValue, "line 1: vertex 0 has a NaN or infinite weight");
  expectError(write("wbig.obj", "v 1 2 3 1e999\n"), ErrorCode::NonFiniteValue, "weight");
  expectError(write("wtiny.obj", "v 1e300 2 3 1e-300\n"), ErrorCode::NonFiniteValue, "once divided by its weight");
  expectError(write("vt0.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/0 2 3\n"), ErrorCode::UnreadableFile, "'1/0' is not a corner");
  expectError(write("vn0.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//0 2 3\n"), ErrorCode::UnreadableFile, "'1//0' is not a corner");
}

// Numbers beyond the double range are read in the C locale whatever the program's: under a
// comma-decimal locale (a Qt program calls setlocale(LC_ALL, "")) "1.5e999" was read as 1.
TEST_F(MeshIoTest, OutOfRangeNumbersIgnoreTheProgramsLocale) {
  const std::string locales = (dir_ / "locales").string();
  fs::create_directories(locales);
  const std::string make = "localedef -i de_DE -f UTF-8 " + locales + "/de_DE.UTF-8 > /dev/null 2>&1";
  if (std::system(make.c_str()) != 0) GTEST_SKIP() << "cannot build a de_DE locale here (localedef, locales sources)";
  const char* old_path = std::getenv("LOCPATH");
  const std::string saved_path = old_path ? old_path : "";
  ::setenv("LOCPATH", locales.c_str(), 1);
  const std::string saved_numeric = std::setlocale(LC_NUMERIC, nullptr);
  const bool switched = std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr;
  if (switched) {
    expectError(write("big.obj", "v 1.5e999 0 0\n"), ErrorCode::NonFiniteValue, "vertex 0");
    EXPECT_EQ(loadMesh(write("tiny.obj", "v 7.25e-400 0 0\n")).vertices[0].x(), 0.0);
    expectError(write("big.off", "OFF\n1 0 0\n1.5e999 0 0\n"), ErrorCode::NonFiniteValue, "vertex 0");
  }
  std::setlocale(LC_NUMERIC, saved_numeric.c_str());
  if (old_path) ::setenv("LOCPATH", saved_path.c_str(), 1);
  else ::unsetenv("LOCPATH");
  if (!switched) GTEST_SKIP() << "setlocale(LC_NUMERIC, de_DE.UTF-8) failed";
}

TEST_F(MeshIoTest, UppercaseExtensionUsesThePlyReader) {
  const Mesh mesh = loadMesh(write("UPPER.PLY", readBytes(projectMesh("point.ply"))));
  EXPECT_EQ(mesh.vertices.size(), 1u);
}

// The real benchmark models (when present) load with the counts of ../shared/meshes/README.md.
TEST(MeshIo, RealModelsLoadWithTheReadmeCounts) {
  const Counts models[] = {
      {"dragon.ply", 437645, 871414},    {"dragon_res2.ply", 100250, 202520},
      {"dragon_res3.ply", 22998, 47794}, {"dragon_res4.ply", 5205, 11102},
      {"bunny_lowres.ply", 1839, 3674},  {"bunny00.off", 37706, 75408},
      {"armadillo.off", 26002, 52000},   {"hand.off", 1197, 2390},
      {"fandisk.off", 6475, 12946},      {"ChineseDragon-10kv.off", 10000, 19994},
      {"oblong.off", 422, 840},          {"cube.off", 8, 12},
  };
  int found = 0;
  for (const auto& m : models) {
    const std::string path = findRealMesh(m.file);
    if (path.empty()) continue;
    ++found;
    SCOPED_TRACE(path);
    const Mesh mesh = loadMesh(path);
    EXPECT_EQ(mesh.vertices.size(), m.vertices);
    EXPECT_EQ(mesh.triangles.size(), m.triangles);
  }
  if (found == 0) GTEST_SKIP() << missingMeshMessage("dragon.ply");
}

}  // namespace
}  // namespace cdist
