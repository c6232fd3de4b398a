#pragma once
// Locale-independent, allocation-free parsing of the text model formats (PLY, OFF): lines
// split into words in place, and words parsed as numbers.
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace cdist::detail {

/// Splits `line` at blanks (space, tab, CR, FF, VT) into `words` (views into `line`).
inline void splitWords(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
}

/// Reads `text` line by line from `pos`; returns false at the end. Advances `pos` past the
/// newline and counts lines in `line_number`.
inline bool nextLine(std::string_view text, std::size_t& pos, std::size_t& line_number, std::string_view& line) {
  if (pos >= text.size()) return false;
  std::size_t end = text.find('\n', pos);
  if (end == std::string_view::npos) end = text.size();
  line = text.substr(pos, end - pos);
  pos = end + 1;
  ++line_number;
  return true;
}

/// Parses the whole of `word` as a decimal number (a leading '+' allowed; "nan", "inf"
/// accepted, so that they are reported later as non-finite coordinates). A value out of
/// double range gives ±inf (or 0 on underflow). @return false if `word` is not a number.
inline bool parseNumber(std::string_view word, double& value) {
  const char* first = word.data();
  const char* last = first + word.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && (*first == '+' || *first == '-')) return false;  // "+-1" is not a number
  }
  value = 0;
  const auto result = std::from_chars(first, last, value);
  if (result.ptr != last) return false;
  if (result.ec == std::errc::result_out_of_range) {
    value = std::strtod(std::string(word).c_str(), nullptr);
    return true;
  }
  return result.ec == std::errc();
}

/// Parses `word` as a non-negative integer below 2^32 (an index or a count).
inline bool parseIndex(std::string_view word, std::uint32_t& value) {
  const auto result = std::from_chars(word.data(), word.data() + word.size(), value);
  return result.ec == std::errc() && result.ptr == word.data() + word.size();
}

}  // namespace cdist::detail
