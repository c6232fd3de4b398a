#pragma once
// Shared by the small CCD benchmarks: the results and per-query times of a run of queries,
// and the statistics they report.
#include <cdist/ccd/ccd.hpp>

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace cdist::bench {

/// One run of queries: per-query wall-clock times (µs), answers, mean exact distance calls.
struct QueryRun {
  std::vector<double> micros;
  std::vector<ccd::CcdResult> results;
  double distance_calls = 0;
};

/// The p-quantile (nearest rank below) of the values.
inline double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * double(v.size() - 1))];
}

inline double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

}  // namespace cdist::bench
