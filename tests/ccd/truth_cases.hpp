#pragma once
// Bodies of the CCD tests paired with their ground-truth twins (tests/ccd_truth), for the
// tests that check random scenes against the ground truth.
#include <cdist/ccd/body.hpp>

#include <random>
#include <vector>

#include "test_helpers.hpp"
#include "truth_scene.hpp"

namespace cdist::ccd::testing {

/// A body of cdist::ccd and the same shape in the ground truth.
struct TruthCase {
  Body body;
  truth::TruthBody truth;
};

/// A jagged octahedron mesh (drawn from rng), a 0.5 × 2.5 × 0.3 box and a capsule of radius
/// 0.2 and length 1.6: one mesh, one polytope, one round shape.
inline std::vector<TruthCase> meshBoxCapsule(std::mt19937_64& rng) {
  const Mesh octa = jaggedOctahedron(rng, 1.0);
  return {{Body::mesh(octa), truth::meshBody(octa)},
          {Body::box(Vec3(0.5, 2.5, 0.3)), truth::boxBody(Vec3(0.5, 2.5, 0.3))},
          {Body::capsule(0.2, 1.6), truth::capsuleBody(0.2, 1.6)}};
}

}  // namespace cdist::ccd::testing
