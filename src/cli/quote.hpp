#pragma once
// Internal to the CLI: user-supplied text (a CSV field, an option's value, a message that
// quotes a file) shown in a one-line error message (docs/cli.md: the message is one line).

#include <cstddef>
#include <cstdio>
#include <string>

namespace cdist::cli {

/// `text` with its control characters escaped: newline, carriage return and tab as `\n`,
/// `\r`, `\t`, the other bytes below 0x20 and DEL as `\xNN`; everything else (UTF-8
/// included) unchanged. Escaping already escaped text changes nothing.
inline std::string escapeControl(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += ch;
    }
  }
  return out;
}

/// `text` as one CSV field (RFC 4180): in double quotes, with its quotes doubled, when it
/// holds a comma, a double quote, a newline or a carriage return; else unchanged.
inline std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

/// `text` in single quotes for a message: cut to its first 40 bytes (then followed by its
/// length), control characters escaped (escapeControl).
inline std::string quoted(const std::string& text) {
  constexpr std::size_t kMax = 40;
  if (text.size() <= kMax) return "'" + escapeControl(text) + "'";
  return "'" + escapeControl(text.substr(0, kMax)) + "...' (" + std::to_string(text.size()) + " characters)";
}

}  // namespace cdist::cli
