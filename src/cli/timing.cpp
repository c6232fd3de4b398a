// Repeated-batch timing for --timing and the demo.
#include "timing.hpp"

#include <cdist/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

namespace cdist::cli {

void printTimingLine(const std::string& json) {
  std::cerr << json << std::endl;
  if (!std::cerr) throw Error(ErrorCode::UnreadableFile, "cannot write the --timing line to stderr");
}

double monotonicSeconds() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

BatchTiming timeBatch(const std::function<double()>& batch, std::size_t queries, double min_seconds,
                      std::size_t min_repeats) {
  if (queries == 0) {  // no per-query figure exists
    BatchTiming none;
    none.ns_per_query_median = none.ns_per_query_p90 = std::numeric_limits<double>::quiet_NaN();
    return none;
  }
  volatile double sink = 0.0;  // keeps the batch's results alive
  // A tiny batch runs faster than the clock resolves: one timed sample then runs the batch
  // `runs` times back to back, doubling from 1 until a sample takes at least a millisecond.
  std::size_t runs = 1;
  const double start = monotonicSeconds();
  for (;;) {
    const double t0 = monotonicSeconds();
    for (std::size_t r = 0; r < runs; ++r) sink = sink + batch();
    if (monotonicSeconds() - t0 >= 1e-3 || monotonicSeconds() - start >= min_seconds) break;
    runs *= 2;
  }
  std::vector<double> per_query_ns;
  const double measure_start = monotonicSeconds();
  const double queries_per_sample = static_cast<double>(std::max<std::size_t>(queries, 1) * runs);
  while (per_query_ns.size() < min_repeats || monotonicSeconds() - measure_start < min_seconds) {
    const double t0 = monotonicSeconds();
    for (std::size_t r = 0; r < runs; ++r) sink = sink + batch();
    const double t1 = monotonicSeconds();
    per_query_ns.push_back((t1 - t0) * 1e9 / queries_per_sample);
  }
  std::sort(per_query_ns.begin(), per_query_ns.end());
  const std::size_t n = per_query_ns.size();
  BatchTiming timing;
  timing.repeats = n * runs;
  timing.ns_per_query_median = n % 2 == 1 ? per_query_ns[n / 2] : 0.5 * (per_query_ns[n / 2 - 1] + per_query_ns[n / 2]);
  // Nearest-rank 90th percentile.
  const auto rank = static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(n)));
  timing.ns_per_query_p90 = per_query_ns[std::min(n - 1, rank == 0 ? 0 : rank - 1)];
  return timing;
}

}  // namespace cdist::cli
