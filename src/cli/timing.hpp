#pragma once
/// @file timing.hpp
/// Timing a batch of queries the way FORMATS.md asks for `--timing`: the whole batch is run
/// repeatedly until at least a minimum total time has passed, and the per-query figures are
/// the median and 90th percentile over the repeats of (batch time / number of queries).

#include <cstddef>
#include <functional>
#include <string>

namespace cdist::cli {

/// Per-query timings of a repeated batch.
struct BatchTiming {
  double ns_per_query_median = 0.0;  ///< median over repeats of batch time / queries, ns
  double ns_per_query_p90 = 0.0;     ///< 90th percentile of the same, ns
  std::size_t repeats = 0;           ///< how many times the batch ran in the measurement
};

/// Runs `batch` (which answers `queries` queries and returns a checksum of its results, so
/// that the work cannot be optimised away) repeatedly: at least `min_repeats` timed samples
/// and until `min_seconds` have passed in the measurement (after a short calibration). A
/// sample is one run of the batch, or several back to back when one run is shorter than a
/// millisecond (the clock's overhead would otherwise count).
/// @param[in] queries  queries per run of the batch; 0 (an input file holding only comments):
///                     nothing is run and the per-query figures are NaN, which the JSON
///                     line prints as null
BatchTiming timeBatch(const std::function<double()>& batch, std::size_t queries, double min_seconds = 0.2,
                      std::size_t min_repeats = 5);

/// Prints the one JSON line of `--timing` (`json` and a newline) to stderr.
/// @throws Error UnreadableFile when it cannot be written (e.g. stderr is /dev/full): the
///         command then fails (exit 2) although its results were written.
void printTimingLine(const std::string& json);

/// Seconds elapsed on a monotonic clock since some fixed point (for measuring intervals).
double monotonicSeconds();

}  // namespace cdist::cli
