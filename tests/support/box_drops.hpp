#pragma once
// A dynamics engine's cheapest CCD workload, shared by tests/ccd/batch_test.cpp and
// bench/ccd/batch_bench.cpp: independent one-step queries of a box (sides 0.4 × 0.3 × 0.2)
// dropping towards a slab at the origin (sides 3 × 3 × 0.1) from about 1 above it, with
// linear + angular motions of up to 3 turns per step; some hit, some stop short.
#include <cdist/ccd/ccd.hpp>

#include <random>
#include <vector>

namespace cdist::ccd::testing {

inline std::vector<CcdQuery> boxDrops(std::mt19937_64& rng, std::size_t count) {
  constexpr double kPi = 3.14159265358979323846;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<CcdQuery> queries;
  for (std::size_t i = 0; i < count; ++i) {
    const Pose start(Eigen::Translation3d(0.3 * u(rng), 0.2 * u(rng), 1.0 + 0.3 * u(rng)));
    const Vec3 velocity(0.2 * u(rng), 0.2 * u(rng), -0.6 + 0.6 * u(rng));
    const Vec3 angular_velocity(3 * u(rng), 3 * u(rng), 6 * kPi * u(rng));
    queries.push_back({Motion::linearAngular(start, start.translation(), velocity, angular_velocity), Motion::stationary(Pose::Identity())});
  }
  return queries;
}

}  // namespace cdist::ccd::testing
