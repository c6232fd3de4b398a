#pragma once
// Internal: the batch calls' loop over independent queries, on up to `threads` threads.
//
// Starting a thread costs tens of microseconds, while a query of two convex bodies takes
// about one: a dynamics engine's step with a dozen pairs spent 100× longer starting threads
// than querying (ccd_batch_bench, docs/ccd_benchmarks.md). So the calling thread starts
// alone, timing its queries, and starts the other threads only once the work it has not yet
// done is estimated to take longer than kWorthStarting; small or cheap batches never start
// one. Every run(i) is independent, so the results do not depend on how the work was shared.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace cdist::ccd::detail {

/// Estimated remaining work (at the rate measured so far) above which other threads start:
/// several times what starting one costs (30–100 µs, more on a loaded machine).
inline constexpr double kWorthStarting = 250e-6;  // seconds

/// Calls run(i) once for every i in [0, count), on up to `threads` threads (0: the hardware's
/// concurrency), the calling thread among them. An exception from run stops the remaining
/// work; the first one caught is rethrown once every thread has finished.
template <class Run>
void parallelFor(std::size_t count, unsigned threads, const Run& run) {
  // Asked once: glibc reads /sys to answer, which cost more (~6 µs) than a query of two boxes.
  static const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  if (threads == 0) threads = hardware;
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, count));
  std::size_t done = 0;
  if (threads > 1) {
    // Alone first, while the rest looks cheaper than starting a thread.
    const auto start = std::chrono::steady_clock::now();
    for (; done < count; ++done) {
      run(done);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (elapsed / double(done + 1) * double(count - done - 1) > kWorthStarting) {
        ++done;
        break;
      }
    }
  }
  if (threads <= 1 || done == count) {
    for (; done < count; ++done) run(done);
    return;
  }
  std::atomic<std::size_t> next{done};
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](unsigned w) {
    try {
      for (std::size_t i; (i = next.fetch_add(1)) < count;) run(i);
    } catch (...) {
      errors[w] = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  try {
    for (unsigned w = 1; w < threads; ++w) pool.emplace_back(work, w);
  } catch (...) {  // no thread to be had: this one does the rest
  }
  work(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace cdist::ccd::detail
