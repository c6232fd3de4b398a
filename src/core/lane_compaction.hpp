#pragma once
// Internal: writes the lanes of an eight-lane vector that a bit mask selects, in order, to
// consecutive memory — the SSV sweep's "keep the children that pass". One table look-up,
// a variable shift, one lane permutation (vpermd where AVX2 is available) and one store,
// instead of a chain of eight store-and-count steps.

#include <array>
#include <cstdint>

#include "simd_lanes.hpp"

namespace cdist::detail {

/// For every 8-bit mask, the positions of its set bits in increasing order, four bits each
/// (the first in the lowest four bits): 1 KB, and unpacked by one variable shift.
struct LaneCompactionTable {
  std::array<std::uint32_t, 256> packed{};
  constexpr LaneCompactionTable() {
    for (unsigned mask = 0; mask < 256; ++mask) {
      unsigned n = 0;
      for (unsigned k = 0; k < 8; ++k)
        if (mask >> k & 1u) packed[mask] |= k << (4 * n++);
    }
  }
};
inline constexpr LaneCompactionTable kLaneCompaction{};

/// Stores the lanes of `values` whose bit in `mask` (< 256) is set to out[0], out[1], ...
/// and returns how many. Writes all eight slots out[0 .. 7]: `out` needs that room.
inline unsigned compactLanes(const Int8& values, unsigned mask, std::int32_t* out) {
  const Int8 shifts = {0, 4, 8, 12, 16, 20, 24, 28};
  const Int8 lanes = ((Int8{} + std::int32_t(kLaneCompaction.packed[mask])) >> shifts) & 7;
  CDIST_LANES_AT(Int8, out) = __builtin_shuffle(values, lanes);
  return static_cast<unsigned>(__builtin_popcount(mask));
}

}  // namespace cdist::detail
