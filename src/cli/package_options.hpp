#pragma once
// The `--package NAME=DIR` options of the robot subcommands, as URDF reader options.

#include <cdist/error.hpp>
#include <cdist/robot/urdf.hpp>

#include <string>
#include <vector>

#include "quote.hpp"

namespace cdist::cli {

/// UrdfOptions whose package map holds every NAME=DIR.
/// @throws Error InvalidArgument naming the option when one is not of that form, or when a
///         NAME is given twice (which DIR was meant is unknown; the last one used to win).
inline robot::UrdfOptions urdfPackageOptions(const std::vector<std::string>& packages) {
  robot::UrdfOptions u;
  for (const auto& p : packages) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
      throw Error(ErrorCode::InvalidArgument, "--package " + quoted(p) + ": expected NAME=DIR");
    const std::string name = p.substr(0, eq);
    if (!u.packages.emplace(name, p.substr(eq + 1)).second)
      throw Error(ErrorCode::InvalidArgument,
                  "--package " + quoted(p) + ": package " + quoted(name) + " is given twice");
  }
  return u;
}

}  // namespace cdist::cli
