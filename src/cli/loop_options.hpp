#pragma once
// Internal to the CLI: the checks of --tolerance, --max-iterations and --max-seconds shared by `cdist ccd`
// and `cdist ccd-robot` (one message for one mistake, whichever command).

#include <cdist/error.hpp>

#include <cmath>
#include <optional>

namespace cdist::cli {

/// @throws Error InvalidArgument for a tolerance that is not a positive finite number, an
///         iteration budget outside [1, 2^31 − 1] (the library's int), or a time budget that
///         is not a positive finite number of seconds.
inline void checkLoopOptions(const std::optional<double>& tolerance, const std::optional<long long>& max_iterations,
                             const std::optional<double>& max_seconds = std::nullopt) {
  if (tolerance && !(std::isfinite(*tolerance) && *tolerance > 0))
    throw Error(ErrorCode::InvalidArgument, "--tolerance must be a positive number");
  if (max_iterations && (*max_iterations < 1 || *max_iterations > 2147483647LL))
    throw Error(ErrorCode::InvalidArgument, "--max-iterations must be an integer from 1 to 2147483647");
  if (max_seconds && !(std::isfinite(*max_seconds) && *max_seconds > 0))
    throw Error(ErrorCode::InvalidArgument, "--max-seconds must be a positive number of seconds");
}

}  // namespace cdist::cli
