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
#include "support/mesh_paths.hpp"

using namespace cdist;

namespace {

constexpr const char* kUsage =
    "usage: cdist_bench_obstacles [EDGES] [--csv FILE]\n"
    "  UR5 edge queries (robot CCD, chord bound) among 10 ... 10,000 boxes; EDGES per row (default 200)\n";

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(p * double(v.size())))];
}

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
  std::string kind;
  std::vector<double> us;
  int colliding = 0;
  double turns = 0, balls = 0, calls = 0;  // per edge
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
  const int dof = model.jointVectorSize();
  std::vector<Row> rows;
  for (int n : {10, 100, 1000, 10000}) {
    std::mt19937_64 rng(5);
    const ccd::RobotCcd checker(model, scatteredBoxes(n, rng));
    ccd::RobotCcd::Workspace ws = checker.makeWorkspace();
    for (const char* kind : {"short", "long"}) {
      const bool short_edges = std::string(kind) == "short";
      std::mt19937_64 edge_rng(17);  // the same edges for every N
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      Row row;
      row.obstacles = n, row.kind = kind;
      for (int e = 0; e < edges; ++e) {
        std::vector<double> q0(dof), q1(dof);
        for (int j = 0; j < dof; ++j) {
          q0[j] = 3.0 * u(edge_rng);
          q1[j] = short_edges ? q0[j] + 0.1 * u(edge_rng) : 3.0 * u(edge_rng);
        }
        const auto start = std::chrono::steady_clock::now();
        const ccd::RobotCcdResult r = checker.query(q0.data(), q1.data(), ws);
        row.us.push_back(1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        row.colliding += r.collides;
        row.turns += double(r.iterations) / edges;
        row.balls += double(r.ball_checks) / edges;
        row.calls += double(r.distance_calls) / edges;
      }
      rows.push_back(row);
      if (csv.get())
        std::fprintf(csv.get(), "%d,%d,%s,%.3f,%.3f,%d,%.1f,%.1f,%.2f\n", n, edges, kind, percentile(row.us, 0.5),
                     percentile(row.us, 0.9), row.colliding, row.turns, row.balls, row.calls);
    }
  }
  std::printf("UR5 among N boxes, %d edges per row (robot CCD, chord bound, δ = 1e-4)\n\n", edges);
  std::printf("| obstacles | edges | median µs | p90 µs | colliding | loop turns / edge | settled by balls / edge | distance calls / edge |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    std::printf("| %d | %s | %.1f | %.1f | %d | %.1f | %.1f | %.2f |\n", r.obstacles, r.kind.c_str(),
                percentile(r.us, 0.5), percentile(r.us, 0.9), r.colliding, r.turns, r.balls, r.calls);
  return bench::commitCsv(csv, csv_path, "cdist_bench_obstacles") ? 0 : 1;
}
