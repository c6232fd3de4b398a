#pragma once
// Internal: bytes of an input file shown in an error message (the PLY and OFF readers,
// loadMesh's report of assimp's reason).
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace cdist::detail {

/// `bytes` with every byte outside printable ASCII written \xNN, so that bytes of a file
/// (escape sequences) do not reach the terminal through a message.
inline std::string printable(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (const char byte : bytes) {
    const auto c = static_cast<unsigned char>(byte);
    if (c >= 0x20 && c < 0x7f) {
      out += byte;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out;
}

/// A word of a file for a message: printable(word) in single quotes, cut after 80 bytes.
inline std::string quoted(std::string_view word) {
  constexpr std::size_t kMax = 80;
  if (word.size() <= kMax) return "'" + printable(word) + "'";
  return "'" + printable(word.substr(0, kMax)) + "...' (" + std::to_string(word.size()) + " bytes)";
}

}  // namespace cdist::detail
