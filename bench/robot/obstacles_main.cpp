// Robot CCD among many obstacles: the cost of one edge query as the environment grows, for
// the UR5 of ../shared/meshes among N small boxes (a cluttered planning scene, an occupancy
// map of cubes), N = 10 … 10,000. How the query scales with N is set by the pairs it settles
// at τ = 0 on their bounding balls (one per link element and obstacle) and by the loops of
// the pairs within the links' reach.
//
// Usage: cdist_bench_obstacles [EDGES] [--csv FILE]
// EDGES (default 200, at least 10) edges per row, of two kinds: short (a planner's local step:
// q0 + U(−0.1, 0.1) rad per joint) and long (q0 and q1 independent, U(−3, 3) rad per joint).
// Boxes of side 0.05 at uniform random positions in the ball of radius 2 m about the base,
// none within 0.3 m of the base (fixed seed: every run and every commit see the same scene).
// Answers are not checked against a ground truth here (tests/robot_ccd does that); the table
// reports how many edges collide so that runs can be compared.
// Output: a human table on stdout and, with --csv, one row per (N, edge kind).
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/robot/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "csv_file.hpp"
#include "edge_timing.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;

namespace {

constexpr const char* kUsage =
    "usage: cdist_bench_obstacles [EDGES] [--csv FILE]\n"
    "  UR5 edge queries (robot CCD, chord bound) among 10 ... 10,000 boxes; EDGES per row (default 200)\n";

std::vector<ccd::Obstacle> scatteredBoxes(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<ccd::Obstacle> boxes;
  while (int(boxes.size()) < n) {
    const Vec3 p(u(rng), u(rng), u(rng));
    if (p.norm() > 2.0 || p.norm() < 0.3) continue;
    Pose pose = Pose::Identity();
    pose.translation() = p;
    boxes.push_back({ccd::Body::box(Vec3(0.05, 0.05, 0.05)), pose, "box" + std::to_string(boxes.size())});
  }
  return boxes;
}

struct Row {
  int obstacles = 0;
  bench::EdgeRow timed;
};

}  // namespace

int main(int argc, char** argv) {
  int edges = 200;
  std::string csv_path;
  if (const int code = bench::parseSizeAndCsv(argc, argv, kUsage, 10, edges, csv_path); code >= 0) return code;
  const std::string urdf = testing::findRealMesh("ur5/urdf/ur5_robot.urdf");
  if (urdf.empty()) {
    std::fprintf(stderr, "cdist_bench_obstacles: %s\n", testing::missingMeshMessage("ur5/urdf/ur5_robot.urdf").c_str());
    return 1;
  }
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "cdist_bench_obstacles",
                      "obstacles,edges,kind,us_median,us_p90,colliding,loop_turns_per_edge,"
                      "pairs_settled_by_balls_per_edge,distance_calls_per_edge\n"))
    return 1;
  const robot::RobotModel model = robot::loadUrdf(urdf);
  std::vector<Row> rows;
  for (int n : {10, 100, 1000, 10000}) {
    std::mt19937_64 rng(5);
    const ccd::RobotCcd checker(model, scatteredBoxes(n, rng));
    ccd::RobotCcd::Workspace ws = checker.makeWorkspace();
    for (const char* kind : {"short", "long"}) {
      Row row;
      row.timed = bench::timeEdges(checker, ws, kind, edges, 17, 3.0, 3.0);
      row.obstacles = n;
      rows.push_back(row);
      if (csv.get())
        std::fprintf(csv.get(), "%d,%d,%s,%.3f,%.3f,%d,%.1f,%.1f,%.2f\n", n, edges, kind, row.timed.median(),
                     row.timed.p90(), row.timed.colliding, row.timed.turns, row.timed.balls, row.timed.calls);
    }
  }
  std::printf("UR5 among N boxes, %d edges per row (robot CCD, chord bound, δ = 1e-4)\n\n", edges);
  std::printf("| obstacles | edges | median µs | p90 µs | colliding | loop turns / edge | settled by balls / edge | distance calls / edge |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    std::printf("| %d | %s | %.1f | %.1f | %d | %.1f | %.1f | %.2f |\n", r.obstacles, r.timed.kind.c_str(),
                r.timed.median(), r.timed.p90(), r.timed.colliding, r.timed.turns, r.timed.balls, r.timed.calls);
  return bench::commitCsv(csv, csv_path, "cdist_bench_obstacles") ? 0 : 1;
}
