#pragma once
// Internal to the CLI: the checks of --tolerance and --max-iterations shared by `cdist ccd`
// and `cdist ccd-robot` (one message for one mistake, whichever command).

#include <cdist/error.hpp>

#include <cmath>
#include <optional>

namespace cdist::cli {

/// @throws Error InvalidArgument for a tolerance that is not a positive finite number, or an
///         iteration budget outside [1, 2^31 − 1] (the library's int).
inline void checkLoopOptions(const std::optional<double>& tolerance, const std::optional<long long>& max_iterations) {
  if (tolerance && !(std::isfinite(*tolerance) && *tolerance > 0))
    throw Error(ErrorCode::InvalidArgument, "--tolerance must be a positive number");
  if (max_iterations && (*max_iterations < 1 || *max_iterations > 2147483647LL))
    throw Error(ErrorCode::InvalidArgument, "--max-iterations must be an integer from 1 to 2147483647");
}

}  // namespace cdist::cli
