#include <cdist/error.hpp>

#include <cstdio>

namespace cdist {

std::string formatNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

const char* toString(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::FileNotFound: return "file_not_found";
    case ErrorCode::UnreadableFile: return "unreadable_file";
    case ErrorCode::EmptyModel: return "empty_model";
    case ErrorCode::NonFiniteValue: return "non_finite_value";
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::InvalidModel: return "invalid_model";
  }
  return "unknown";
}

}  // namespace cdist
