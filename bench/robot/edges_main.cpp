// Edge validation, the query a sampling-based planner makes for every roadmap edge: a robot
// moving on a straight joint-space segment among obstacles. Compares cdist's certified robot
// CCD (cdist::robot_ccd, with the chord bound of ARCHITECTURE fact 8 and with the
// trajectory-length bound) against the discrete checker planners use (FCL collision tests at
// 1 % and 0.1 % of the edge), on the puma560 (arm), irb2400 and ur5 of ../shared/meshes.
//
// Usage: cdist_bench_edges [--edges N] [--grazing N] [--seed S] [--csv FILE]
// Random edges: random joint vectors within 0.8 of each joint's limits, both ends
// collision-free, half of them long (two independent samples) and half short (q0 + N(0, 0.5)
// per joint), among four boxes scaled to the arm's reach (one a thin plate). Grazing edges: a
// fast sweep of the first joint past a 1 mm cube that overlaps the tip link by 0.05–0.5 mm
// mid-edge (a wire, a sharp edge). Every method runs once per edge, in a random order per
// edge; times are per edge (median, p90). A missed collision is an edge on which the ground
// truth (tests/robot_ccd/robot_truth.hpp: FCL distances, Lipschitz-certified bisection) finds
// the robot within 1e-5 of an obstacle and the method answers "free".
// Output: a human table on stdout and, with --csv, one CSV row per (model, method).
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/robot/urdf.hpp>

#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "random_joints.hpp"
#include "robot_truth.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using cdist::robot_ccd_test::randomWithinLimits;
using cdist::robot_ccd_test::TruthObstacle;
using cdist::robot_ccd_test::TruthScene;

namespace {

constexpr double kTolerance = 1e-4;  // the CCD tolerance δ; the truth's contact distance is δ / 10

struct ModelSpec {
  const char* label;
  const char* urdf;
};
const ModelSpec kModels[] = {{"Puma 560 (arm)", "puma560/puma560_description/urdf/puma560_robot_expanded.urdf"},
                             {"IRB 2400", "irb2400/urdf/irb2400.urdf"},
                             {"UR5", "ur5/urdf/ur5_robot.urdf"}};

struct BoxSpec {
  Vec3 size;
  Vec3 centre;
};

// Four boxes around the arm, scaled to its reach R; the third is a thin plate.
std::vector<BoxSpec> obstacleSet(double R) {
  return {{Vec3(0.2, 0.2, 0.8) * R, Vec3(0.55, 0.3, 0.3) * R},
          {Vec3(0.15, 0.5, 0.15) * R, Vec3(-0.4, 0.5, 0.6) * R},
          {Vec3(0.005, 0.5, 0.5) * R, Vec3(0.2, -0.6, 0.4) * R},
          {Vec3(0.3, 0.3, 0.3) * R, Vec3(-0.5, -0.45, 0.2) * R}};
}

Pose at(const Vec3& c) {
  Pose p = Pose::Identity();
  p.translation() = c;
  return p;
}

double reach(const robot::RobotModel& m) {
  std::mt19937_64 rng(1);
  double r = 0;
  for (int i = 0; i < 50; ++i) {
    const auto poses = m.forwardKinematics(randomWithinLimits(m, rng, 1.0));
    for (std::size_t k = 0; k < m.links().size(); ++k)
      for (const auto& p : m.links()[k].points) r = std::max(r, (poses[k] * p).norm());
  }
  return r;
}

// The discrete checker: FCL collision tests of every link element against every obstacle at
// τ = i / steps, i = 0..steps, stopping at the first collision; each pair is first tested with
// its bounding balls (as a broad phase would). It uses the same FCL geometries as the CCD.
class DiscreteChecker {
 public:
  explicit DiscreteChecker(const ccd::RobotCcd& ccd) : ccd_(ccd), poses_(ccd.model().links().size()) {}
  bool collides(const std::vector<double>& q0, const std::vector<double>& q1, int steps) {
    std::vector<double> q(q0.size());
    for (int i = 0; i <= steps; ++i) {
      const double s = double(i) / steps;
      for (std::size_t c = 0; c < q.size(); ++c) q[c] = q0[c] + s * (q1[c] - q0[c]);
      ccd_.model().forwardKinematics(q.data(), poses_.data());
      for (std::size_t k = 0; k < poses_.size(); ++k)
        for (const auto& shape : ccd_.linkShapes(int(k))) {
          const Pose pa = poses_[k] * shape.origin;
          const Vec3 ca = pa * shape.body.boundingCenter();
          for (const auto& o : ccd_.environment()) {
            const Vec3 cb = o.pose * o.body.boundingCenter();
            if ((ca - cb).norm() > shape.body.boundingRadius() + o.body.boundingRadius()) continue;
            fcl::CollisionRequest<double> request;
            fcl::CollisionResult<double> result;
            if (fcl::collide(shape.body.fclGeometry().get(), pa, o.body.fclGeometry().get(), o.pose, request, result) > 0)
              return true;
          }
        }
    }
    return false;
  }

 private:
  const ccd::RobotCcd& ccd_;
  std::vector<Pose> poses_;
};

struct Method {
  std::string name;
  std::vector<double> seconds;  // per edge
  int collides = 0, missed = 0, unresolved = 0;
  long distance_calls = 0, iterations = 0, slab_checks = 0, ball_checks = 0;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5))];
}

std::string fmt(double v, int digits = 1) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

struct Row {
  std::string label;
  int edges = 0, truth_contacts = 0;
  std::vector<Method> methods;
};

Row emptyRow(const std::string& label) {
  Row row;
  row.label = label;
  row.methods.resize(4);
  row.methods[0].name = "ours (displacement bound)";
  row.methods[1].name = "ours (trajectory bound)";
  row.methods[2].name = "discrete 1 % (101 samples)";
  row.methods[3].name = "discrete 0.1 % (1001 samples)";
  return row;
}

// Runs the four methods on one edge and adds their outcomes to the row. The methods run in a
// random order per edge (fixed seed), so that none always runs first or always right after
// a given other one (caches warmed or flushed by the previous method).
void measure(Row& row, const ccd::RobotCcd& ccd, const TruthScene& truth, const std::vector<double>& q0,
             const std::vector<double>& q1) {
  using Clock = std::chrono::steady_clock;
  DiscreteChecker discrete(ccd);
  auto ws = ccd.makeWorkspace();
  ++row.edges;
  const bool touches = truth.firstTouch(q0, q1, kTolerance / 10).touches;
  row.truth_contacts += touches;
  int order[4] = {0, 1, 2, 3};
  std::mt19937 shuffle_rng(static_cast<unsigned>(row.edges));
  std::shuffle(order, order + 4, shuffle_rng);
  for (int m : order) {
    Method& method = row.methods[m];
    bool hit = false;
    const auto start = Clock::now();
    if (m < 2) {
      ccd::RobotCcdOptions options;
      options.tolerance = kTolerance;
      options.bound = m == 0 ? robot::BoundForm::Chord : robot::BoundForm::Trajectory;
      options.check_limits = false;  // the short edges may leave the limits a little
      const auto r = ccd.query(q0.data(), q1.data(), ws, options);
      hit = r.collides;
      method.unresolved += r.status == ccd::CcdStatus::Unresolved;
      method.distance_calls += r.distance_calls;
      method.iterations += r.iterations;
      method.slab_checks += r.slab_checks;
      method.ball_checks += r.ball_checks;
    } else {
      hit = discrete.collides(q0, q1, m == 2 ? 100 : 1000);
    }
    method.seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    method.collides += hit;
    method.missed += touches && !hit;
  }
}

// Random edges among the obstacle set.
Row runRandom(const ModelSpec& spec, const robot::RobotModel& model, int edges, std::uint64_t seed) {
  const double R = reach(model);
  std::vector<ccd::Obstacle> obstacles;
  std::vector<TruthObstacle> truth_obstacles;
  for (const auto& b : obstacleSet(R)) {
    obstacles.push_back({ccd::Body::box(b.size), at(b.centre), "box"});
    truth_obstacles.push_back({robot_ccd_test::boxMesh(b.size), at(b.centre)});
  }
  const ccd::RobotCcd ccd(model, obstacles);
  const TruthScene truth(model, truth_obstacles);
  Row row = emptyRow(spec.label);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 0.5);
  while (row.edges < edges) {
    const auto q0 = randomWithinLimits(model, rng, 0.8);
    auto q1 = randomWithinLimits(model, rng, 0.8);
    if (row.edges % 2) {
      for (std::size_t c = 0; c < q1.size(); ++c) q1[c] = q0[c] + N(rng);
    }
    // A planner's edge joins two free configurations.
    if (truth.collides(q0) || truth.collides(q1)) continue;
    measure(row, ccd, truth, q0, q1);
  }
  return row;
}

// Grazing edges: the first joint sweeps 2.5 rad (the others random, fixed), and a 1 mm cube
// (a wire, a sharp edge) overlaps the tip link by 0.05–0.5 mm at a random time in
// [0.45, 0.55], across the link's motion — the contacts a discrete checker can step over.
Row runGrazing(const ModelSpec& spec, const robot::RobotModel& model, int edges, std::uint64_t seed) {
  int tip = -1;
  for (std::size_t k = 0; k < model.links().size(); ++k)
    if (!model.links()[k].points.empty()) tip = int(k);
  Row row = emptyRow(spec.label);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  const double side = 1e-3;
  while (row.edges < edges) {
    auto q0 = randomWithinLimits(model, rng, 0.5), q1 = q0;
    q0[0] = -1.25;
    q1[0] = 1.25;
    const double tm = 0.45 + 0.1 * U(rng), depth = 5e-5 + 4.5e-4 * U(rng);
    std::vector<double> qm(q0.size()), qa(q0.size());
    for (std::size_t i = 0; i < qm.size(); ++i)
      qm[i] = q0[i] + tm * (q1[i] - q0[i]), qa[i] = q0[i] + (tm + 1e-4) * (q1[i] - q0[i]);
    const auto poses = model.forwardKinematics(qm), ahead = model.forwardKinematics(qa);
    const auto& points = model.links()[tip].points;
    Vec3 v = Vec3::Zero();
    for (const auto& p : points)
      if ((ahead[tip] * p - poses[tip] * p).norm() > v.norm()) v = ahead[tip] * p - poses[tip] * p;
    const Vec3 u = v.cross(Vec3::UnitZ()).normalized(), w = v.cross(u).normalized();
    const Vec3 dirs[4] = {u, -u, w, -w};
    const Vec3 n = dirs[rng() % 4];
    Vec3 extreme = poses[tip] * points[0];
    for (const auto& p : points)
      if (n.dot(poses[tip] * p) > n.dot(extreme)) extreme = poses[tip] * p;
    const Pose cube = at(extreme + n * (0.5 * side - depth));
    const ccd::RobotCcd ccd(model, {{ccd::Body::box(Vec3::Constant(side)), cube, "cube"}});
    const TruthScene truth(model, {{robot_ccd_test::boxMesh(Vec3::Constant(side)), cube}});
    if (truth.collides(q0) || truth.collides(q1)) continue;
    measure(row, ccd, truth, q0, q1);
  }
  return row;
}

void printTable(const std::string& title, const std::vector<Row>& rows, std::ostringstream& csv, const std::string& set) {
  std::cout << title << "\n\n"
               "| model | method | median | p90 | edges reported colliding | missed (truth collides, method says free) | of them unresolved | distance calls per edge | loop turns per edge | slab steps per edge | pairs settled by balls per edge |\n"
               "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : rows) {
    for (const auto& m : r.methods) {
      const bool ours = m.name.rfind("ours", 0) == 0;
      auto per = [&](long v) { return ours ? fmt(double(v) / r.edges, 1) : std::string("—"); };
      std::cout << "| " << r.label << " | " << m.name << " | " << fmt(1e6 * percentile(m.seconds, 0.5)) << " | "
                << fmt(1e6 * percentile(m.seconds, 0.9)) << " | " << m.collides << " | " << m.missed << " of "
                << r.truth_contacts << " | " << (ours ? std::to_string(m.unresolved) : std::string("—")) << " | "
                << per(m.distance_calls) << " | " << per(m.iterations) << " | "
                << per(m.slab_checks) << " | " << per(m.ball_checks) << " |\n";
      csv << set << ",\"" << r.label << "\",\"" << m.name << "\"," << r.edges << ',' << r.truth_contacts << ','
          << 1e6 * percentile(m.seconds, 0.5) << ',' << 1e6 * percentile(m.seconds, 0.9) << ',' << m.collides << ','
          << m.missed << ',' << m.unresolved << ',' << (ours ? double(m.distance_calls) / r.edges : 0.0) << ','
          << (ours ? double(m.iterations) / r.edges : 0.0) << ',' << (ours ? double(m.slab_checks) / r.edges : 0.0)
          << ',' << (ours ? double(m.ball_checks) / r.edges : 0.0) << '\n';
    }
  }
  std::cout << "\nRatios (same run): trajectory / displacement bound for distance calls and for loop turns; "
               "median time per edge 0.1 % discrete / ours (displacement)\n";
  // A ratio of two counts, "— (0 / 0)" when neither bound needed any.
  auto countRatio = [&](long trajectory, long displacement) {
    if (trajectory == 0 && displacement == 0) return std::string("— (0 / 0)");
    return fmt(double(trajectory) / std::max(1L, displacement), 3);
  };
  for (const auto& r : rows)
    std::cout << "  " << r.label << ": " << countRatio(r.methods[1].distance_calls, r.methods[0].distance_calls) << ", "
              << fmt(double(r.methods[1].iterations) / std::max(1L, r.methods[0].iterations), 3) << ", "
              << fmt(percentile(r.methods[3].seconds, 0.5) / percentile(r.methods[0].seconds, 0.5), 2) << "\n";
  std::cout << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  int edges = 200, grazing = 40;
  std::uint64_t seed = 2024;
  std::string csv_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--edges" && i + 1 < argc) edges = std::max(2, std::atoi(argv[++i]));
    else if (a == "--grazing" && i + 1 < argc) grazing = std::max(2, std::atoi(argv[++i]));
    else if (a == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--csv" && i + 1 < argc) csv_path = argv[++i];
    else {
      std::cerr << "usage: cdist_bench_edges [--edges N] [--grazing N] [--seed S] [--csv FILE]\n";
      return a == "--help" ? 0 : 2;
    }
  }
  std::vector<Row> random_rows, grazing_rows;
  for (const auto& spec : kModels) {
    const std::string path = cdist::testing::findRealMesh(spec.urdf);
    if (path.empty()) {
      std::cerr << "skipping " << spec.label << ": " << cdist::testing::missingMeshMessage(spec.urdf) << "\n";
      continue;
    }
    const robot::RobotModel model = robot::loadUrdf(path);
    random_rows.push_back(runRandom(spec, model, edges, seed));
    grazing_rows.push_back(runGrazing(spec, model, grazing, seed + 1));
  }
  std::ostringstream csv;
  csv << "set,model,method,edges,truth_contacts,us_median,us_p90,reported_colliding,missed,unresolved,distance_calls_per_edge,"
         "loop_turns_per_edge,slab_steps_per_edge,ball_settled_per_edge\n";
  printTable("Random edges: " + std::to_string(edges) + " per model (seed " + std::to_string(seed) +
                 "), both ends free, among four boxes scaled to the reach; times per edge in µs",
             random_rows, csv, "random");
  printTable("Grazing edges: " + std::to_string(grazing) + " per model (seed " + std::to_string(seed + 1) +
                 "), a 1 mm cube overlapping the tip link by 0.05-0.5 mm mid-sweep; times per edge in µs",
             grazing_rows, csv, "grazing");
  if (!csv_path.empty()) {
    std::ofstream out(csv_path);
    out << csv.str();
    if (!out) {
      std::cerr << csv_path << ": cannot write the CSV\n";
      return 2;
    }
  }
  return 0;
}
