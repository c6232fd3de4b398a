#pragma once
/// @file error.hpp
/// The one exception type of cdist. Every failure that a caller can cause (a missing file,
/// a malformed model, a non-finite number, an argument out of range) is reported as a
/// cdist::Error carrying an ErrorCode, so that callers can branch on the kind of failure and
/// print `what()`, which names the file, line or key involved.

#include <stdexcept>
#include <string>

namespace cdist {

/// The kind of a failure.
enum class ErrorCode {
  FileNotFound,     ///< a named file does not exist or cannot be opened
  UnreadableFile,   ///< the file exists but its contents cannot be parsed
  EmptyModel,       ///< the model has no vertices
  NonFiniteValue,   ///< a coordinate, pose or parameter is NaN or infinite
  InvalidArgument,  ///< a value is out of its allowed range (zero quaternion, bad size, ...)
  InvalidModel,     ///< a structurally wrong model (e.g. an URDF with a cycle)
};

/// Returns a short, stable name for the code ("file_not_found", ...).
const char* toString(ErrorCode code) noexcept;

/// A number as error messages show it: up to 6 significant digits, in exponent form when
/// very large or small ("0.25", "1e-300", "4.2e+99", "nan", "inf").
std::string formatNumber(double x);

/// The exception thrown by every cdist function that can fail on its input.
class Error : public std::runtime_error {
 public:
  /// @param[in] code    the kind of failure
  /// @param[in] message a complete sentence naming the file, line or key involved
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}

  /// The kind of failure.
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace cdist
