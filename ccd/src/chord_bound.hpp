#pragma once
// Internal: the chord 2 sin(x/2) of a small angle from above, without trigonometry.
//
// For 0 ≤ x ≤ 1 the sine's Taylor polynomial of degree 9 at x/2 (the alternating series cut
// after a positive term bounds the sine from above for every x ≥ 0) exceeds the chord by less
// than the next term, x¹¹ / (2¹⁰ · 11!) ≤ 2.5e-11 x. The step inversion (bounds.cpp) and the
// distance recall (distance_recall.hpp) use it for the small angles they meet most: steps near
// contact, and angles near whole turns once reduced.

namespace cdist::ccd::detail {

// Horner in z = x² with the coefficients as products (a division by 24 would not be turned
// into one, and the step inversion waits for this value); their rounding is far below the
// margins the callers keep.
inline constexpr double kChordC3 = -1.0 / 24, kChordC5 = 1.0 / 1920, kChordC7 = -1.0 / 322560,
                        kChordC9 = 1.0 / 92897280;

/// ≥ 2 sin(x/2) for 0 ≤ x ≤ 1, within 2.5e-11 x.
inline double chordPolynomial(double x) {
  const double z = x * x;
  return x * (1 + z * (kChordC3 + z * (kChordC5 + z * (kChordC7 + z * kChordC9))));
}

/// The derivative of chordPolynomial in x.
inline double chordPolynomialSlope(double x) {
  const double z = x * x;
  return 1 + z * (3 * kChordC3 + z * (5 * kChordC5 + z * (7 * kChordC7 + z * (9 * kChordC9))));
}

}  // namespace cdist::ccd::detail
