#pragma once
// Internal to the CLI: parsing an option's value with a library parser (parseDispMethod,
// parseBoundKind, …) whose error names the value but not the option it came from.
#include <cdist/error.hpp>

#include <string>

namespace cdist::cli {

/// parse(value), its Error prefixed with the option: "--method: unknown DISP method 'fast' (…)".
template <class Parse>
auto parseOptionValue(const char* option, const std::string& value, const Parse& parse) {
  try {
    return parse(value);
  } catch (const Error& e) {
    throw Error(e.code(), std::string(option) + ": " + e.what());
  }
}

}  // namespace cdist::cli
