#pragma once
// Random joint vectors within a robot's limits, shared by the robot CCD tests and
// bench/robot/edges_main.cpp (no GoogleTest here, so that the benchmark can include it).
#include <cdist/robot/robot_model.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace cdist::robot_ccd_test {

/// A uniformly random joint vector within the limits (scaled about their middle by `range`);
/// joints without finite limits in [−π, π]. Values of unactuated entries stay 0.
inline std::vector<double> randomWithinLimits(const robot::RobotModel& m, std::mt19937_64& rng, double range = 1.0) {
  constexpr double kPi = 3.14159265358979323846;
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> q(m.jointVectorSize(), 0.0);
  for (int j : m.actuatedJoints()) {
    const robot::Joint& joint = m.joints()[j];
    const double lo = std::isfinite(joint.lower) ? joint.lower : -kPi;
    const double hi = std::isfinite(joint.upper) ? joint.upper : kPi;
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo) * range;
    q[joint.value_index] = mid - half + 2 * half * U(rng);
  }
  return q;
}

}  // namespace cdist::robot_ccd_test
