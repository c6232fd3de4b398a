#pragma once
// Shared by the robot CCD benchmarks that time edge queries without a ground truth
// (cdist_bench_obstacles, cdist_bench_chain_self): one row of edges of one kind, each query
// timed alone, with the per-edge counts that let runs be compared.
#include <cdist/ccd/robot_ccd.hpp>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

namespace cdist::bench {

/// The p-quantile of v (p in [0, 1]), the element at rank ⌊p n⌋.
inline double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(p * double(v.size())))];
}

/// One row: times per edge (µs) and counts per edge.
struct EdgeRow {
  std::string kind;
  std::vector<double> us;
  int colliding = 0;
  double turns = 0, balls = 0, calls = 0;  // loop turns, pairs settled by balls, distance calls
  double median() const { return percentile(us, 0.5); }
  double p90() const { return percentile(us, 0.9); }
};

/// Times `edges` queries of `checker` (workspace `ws`, default options): q0 = `start` · U(−1, 1)
/// per joint, q1 = q0 + 0.1 U(−1, 1) ("short": a planner's local step) or `reach` · U(−1, 1)
/// ("long"), from a generator seeded with `seed` (the same edges for every row of a kind).
inline EdgeRow timeEdges(const ccd::RobotCcd& checker, ccd::RobotCcd::Workspace& ws, const char* kind, int edges,
                         std::uint64_t seed, double start, double reach) {
  const bool short_edges = std::string(kind) == "short";
  const int dof = checker.model().jointVectorSize();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  EdgeRow row;
  row.kind = kind;
  for (int e = 0; e < edges; ++e) {
    std::vector<double> q0(dof), q1(dof);
    for (int j = 0; j < dof; ++j) {
      q0[j] = start * u(rng);
      q1[j] = short_edges ? q0[j] + 0.1 * u(rng) : reach * u(rng);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const ccd::RobotCcdResult r = checker.query(q0.data(), q1.data(), ws);
    row.us.push_back(1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    row.colliding += r.collides;
    row.turns += double(r.iterations) / edges;
    row.balls += double(r.ball_checks) / edges;
    row.calls += double(r.distance_calls) / edges;
  }
  return row;
}

}  // namespace cdist::bench
