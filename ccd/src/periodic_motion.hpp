#pragma once
// Internal: when the bodies' configuration repeats, one period of it decides the interval.
//
// A body that turns about a world-fixed line without moving along anything (v = 0 in
// motion.hpp's form x(τ) = exp(τ[ω]) (x − c) + c + τ v) is back at its start pose after every
// full turn: its pose at τ + 2π/|ω| is its pose at τ, exactly (exp of a multiple of 2π[u] is the
// identity). If the other body is static, the pair's configuration at any τ is then one of those
// on [0, P), P = 2π/|ω|, and a proof that the bodies stay apart over [0, P] proves them apart over
// all of [0, 1], however many turns follow — and a first contact, if any, lies in [0, P). The
// loop therefore stops at τ = P instead of 1 (its "horizon"). This is the spinning rotor,
// fan or tool next to a fixture, whose other turns conservative advancement would walk through
// one by one (each turn's steps as short as the first's, near the fixture) until its iteration
// budget runs out.
//
// Only this case is exact in floating point: a static body (v = ω = 0, as stored) and v = 0 as
// stored. Two bodies turning about one line, or a spin about a moving centre carried along
// with its obstacle, are periodic too, but only when two stored vectors are exactly parallel
// or equal, which rounding makes unprovable in general; they are left to the loop.
//
// The period is computed as 2π / |ω| in floating point (a few ulp off): the horizon is taken
// a relative 1e-9 beyond it, so that it covers the exact period of the stored ω. Periods too
// short for the loop's times to resolve in normal floating point (|ω| > 1e200: spins no
// physical system makes) are not used.
#include <cdist/ccd/motion.hpp>

namespace cdist::ccd::detail {

/// The end of the first period of the pair's configuration under motions a and b, if the pair
/// is periodic as above with a period below 1; else 1 (the whole interval).
inline double periodicHorizon(const Motion& a, const Motion& b) {
  constexpr double kTwoPi = 6.283185307179586;
  const Motion* spinner = nullptr;
  if (a.isStatic()) spinner = &b;
  else if (b.isStatic()) spinner = &a;
  if (spinner == nullptr || !spinner->velocity().isZero(0.0)) return 1.0;
  const double omega = spinner->angle();
  if (!(omega > kTwoPi * (1 + 1e-9)) || !(omega <= 1e200)) return 1.0;
  return kTwoPi / omega * (1 + 1e-9);
}

}  // namespace cdist::ccd::detail
