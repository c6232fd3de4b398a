#pragma once
// Internal: moving a loop's search state in and out of a CcdWarmStart (ccd.hpp) — the
// support-vertex hints and GJK's simplex of the hull level. The closest triangles travel as
// a DistanceHint (distance.hpp).
#include <cdist/ccd/ccd.hpp>

#include <cstdint>

#include "hull_gap.hpp"

namespace cdist::ccd::detail {

/// The loop's starting state from `warm`, its indices checked against these hulls (a state
/// of another pair, with indices beyond them, gives a cold start instead).
inline void loadWarmStart(const CcdWarmStart& warm, const SupportPoints& a, const SupportPoints& b,
                          std::uint32_t& hint_a, std::uint32_t& hint_b, GjkSimplex& simplex) {
  hint_a = warm.support_a, hint_b = warm.support_b;  // (SupportPoints::support checks these)
  simplex = GjkSimplex{};
  bool valid = warm.simplex_size >= 0 && warm.simplex_size <= 4;
  for (int i = 0; valid && i < warm.simplex_size; ++i) valid = warm.simplex_a[i] < a.x.size() && warm.simplex_b[i] < b.x.size();
  if (!valid) return;
  simplex.n = warm.simplex_size;
  for (int i = 0; i < simplex.n; ++i) simplex.a[i] = warm.simplex_a[i], simplex.b[i] = warm.simplex_b[i];
}

/// Stores the loop's final state in `warm`.
inline void saveWarmStart(std::uint32_t hint_a, std::uint32_t hint_b, const GjkSimplex& simplex, CcdWarmStart& warm) {
  warm.support_a = hint_a, warm.support_b = hint_b;
  warm.simplex_size = simplex.n;
  for (int i = 0; i < simplex.n; ++i) warm.simplex_a[i] = simplex.a[i], warm.simplex_b[i] = simplex.b[i];
}

}  // namespace cdist::ccd::detail
