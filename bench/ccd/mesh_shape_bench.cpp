// The exact distance of a mesh to a primitive: cdist's paths (ccd/src/distance.hpp — the box as
// its 12 triangles in FCL's BVH–BVH distance, cdist's own BVH traversals for sphere, capsule and
// cylinder) against FCL's own mesh–shape distance (`fcl::distance` on BVHModel<OBBRSS> and the
// primitive, FCL's GJK solver, which runs GJK on every triangle its traversal reaches), in one
// run, on the same poses.
//
// For each real model (scaled to bounding radius 1) and primitive (about a tenth of its size),
// random poses place the primitive 0.2–0.5 outside the model's bounding centre's unit ball to
// 0.2 inside it, randomly turned: near the surface, where a CCD loop asks for exact distances.
// Each call is cold (no hint from a previous call). Times are medians and p90 over the poses;
// the answers are compared (largest difference of the distances). Where they differ by more
// than 1e-6, a referee says which one is right: brute force over every triangle for a sphere
// or capsule; for a box, FCL's exact triangle–triangle BVH distance to the box's 12 boundary
// triangles (0 if a mesh vertex is inside the box).
// Prints a Markdown table; --csv FILE also writes its rows as CSV (a header line, one line per
// model and primitive; FILE appears only when the run completes).
// Usage: ccd_mesh_shape_bench [POSES] [--csv FILE] [--help]   (POSES: per row, default 200, at least 10)
#include <cdist/ccd/ccd.hpp>
#include <cdist/mesh.hpp>

#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "ccd/test_helpers.hpp"  // brute-force referee, box mesh
#include "query_runs.hpp"
#include "support/mesh_paths.hpp"
#include "csv_file.hpp"

using namespace cdist;
using namespace cdist::ccd;

namespace {

double fclMeshShapeDistance(const Body& mesh, const Pose& qa, const Body& shape, const Pose& qb) {
  fcl::DistanceRequest<double> request(true);
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResult<double> result;
  fcl::distance(mesh.fclGeometry().get(), qa, shape.fclGeometry().get(), qb, request, result);
  return std::max(0.0, result.min_distance);
}

// The box referee: FCL's BVH–BVH distance (exact PQP triangle distances) of the mesh and the
// box's boundary triangles, and 0 when a mesh vertex lies inside the solid box.
double boxReferee(const Body& mesh, const Pose& qm, const Body& box, const Pose& qb) {
  const Vec3 h = 0.5 * box.parameters();
  const Pose to_box = qb.inverse(Eigen::Isometry) * qm;
  for (const Vec3& v : mesh.triangleMesh().vertices)
    if (((to_box * v).cwiseAbs() - h).maxCoeff() <= 0) return 0.0;
  const Body shell = Body::mesh(ccd::testing::boxMesh(box.parameters()));
  fcl::DistanceRequest<double> request(false);
  fcl::DistanceResult<double> result;
  fcl::distance(mesh.fclGeometry().get(), qm, shell.fclGeometry().get(), qb, request, result);
  return std::max(0.0, result.min_distance);
}

template <class Distance>
double timeMicros(const Distance& distance, double& value) {
  const auto t0 = std::chrono::steady_clock::now();
  value = distance();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char kUsage[] =
    "usage: ccd_mesh_shape_bench [POSES] [--csv FILE] [--help]\n"
    "  POSES       random poses per model and primitive (default 200, at least 10)\n"
    "  --csv FILE  also write the table's rows as CSV to FILE\n";

}  // namespace

int main(int argc, char** argv) {
  int poses = 200;
  std::string csv_path;
  if (const int exit_code = bench::parseSizeAndCsv(argc, argv, kUsage, 10, poses, csv_path); exit_code >= 0)
    return exit_code;
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "ccd_mesh_shape_bench",
                      "model,triangles,primitive,poses,cdist_median_us,cdist_p90_us,fcl_median_us,fcl_p90_us,"
                      "fcl_over_cdist,largest_difference,refereed,fcl_off,cdist_off\n"))
    return 1;
  std::printf("Mesh–primitive exact distance, %d poses per row, cold calls; times in µs\n\n", poses);
  std::printf("| model (triangles) | primitive | cdist median | cdist p90 | FCL median | FCL p90 | FCL / cdist (medians) | "
              "largest difference | poses where FCL is off by > 1e-6 (referee) | poses where cdist is |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const char* name : {"bunny_lowres.ply", "bunny00.off", "dragon_res3.ply", "dragon.ply"}) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (path.empty()) {
      std::printf("| %s | skipped: %s |\n", name, cdist::testing::missingMeshMessage(name).c_str());
      continue;
    }
    const Mesh raw = loadMesh(path);
    const Body mesh = Body::mesh(raw, 1.0 / Body::mesh(raw).boundingRadius());
    const std::vector<std::pair<const char*, Body>> shapes = {{"box 0.1 × 0.2 × 0.6", Body::box(Vec3(0.1, 0.2, 0.6))},
                                                              {"sphere r 0.15", Body::sphere(0.15)},
                                                              {"capsule r 0.1, l 0.6", Body::capsule(0.1, 0.6)},
                                                              {"cylinder r 0.1, l 0.6", Body::cylinder(0.1, 0.6)}};
    for (const auto& [label, shape] : shapes) {
      const CcdChecker checker(mesh, shape);
      std::mt19937_64 rng(7);
      std::normal_distribution<double> n;
      std::uniform_real_distribution<double> u(0.8, 1.5);
      std::vector<double> ours, theirs;
      double worst = 0;
      int fcl_off = 0, cdist_off = 0;
      const bool round = shape.kind() == ShapeKind::Sphere || shape.kind() == ShapeKind::Capsule;
      const bool refereed = round || shape.kind() == ShapeKind::Box;
      for (int k = 0; k < poses; ++k) {
        const Vec3 d = Vec3(n(rng), n(rng), n(rng)).normalized();
        const Pose qa = Pose::Identity();
        const Pose qb = makePose(mesh.boundingCenter() + d * u(rng), n(rng), n(rng), n(rng), n(rng));
        double a = 0, b = 0;
        ours.push_back(timeMicros([&] { return checker.separation(qa, qb).upper; }, a));
        theirs.push_back(timeMicros([&] { return fclMeshShapeDistance(mesh, qa, shape, qb); }, b));
        worst = std::max(worst, std::abs(a - b));
        if (refereed && std::abs(a - b) > 1e-6) {
          const double truth = round ? ccd::testing::bruteMeshRound(mesh, qa, shape, qb) : boxReferee(mesh, qa, shape, qb);
          fcl_off += std::abs(b - truth) > 1e-6;
          cdist_off += std::abs(a - truth) > 1e-6;
        }
      }
      const double mo = bench::percentile(ours, 0.5), mt = bench::percentile(theirs, 0.5);
      const std::string off_fcl = refereed ? std::to_string(fcl_off) : "–";
      const std::string off_cdist = refereed ? std::to_string(cdist_off) : "–";
      std::printf("| %s (%zu) | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1e | %s | %s |\n", name, raw.triangles.size(),
                  label, mo, bench::percentile(ours, 0.9), mt, bench::percentile(theirs, 0.9), mt / mo, worst,
                  off_fcl.c_str(), off_cdist.c_str());
      std::fflush(stdout);
      if (csv.get())
        std::fprintf(csv.get(), "%s,%zu,%s,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%s,%s\n", csvField(name).c_str(),
                     raw.triangles.size(), csvField(label).c_str(), poses, mo, bench::percentile(ours, 0.9), mt,
                     bench::percentile(theirs, 0.9), mt / mo, worst, refereed, refereed ? off_fcl.c_str() : "",
                     refereed ? off_cdist.c_str() : "");
    }
  }
  if (!bench::commitCsv(csv, csv_path, "ccd_mesh_shape_bench")) return 1;
  return 0;
}
