#pragma once
// Locale-independent, allocation-free parsing of the text model formats (PLY, OFF): lines
// split into words in place, and words parsed as numbers.
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <locale.h>
#include <stdlib.h>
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
    // ±inf or ±0, as strtod rounds; in the C locale (plain strtod follows the program's
    // locale: under de_DE it stopped at the '.' and read "1.5e999" as 1).
    static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", locale_t{});
    value = strtod_l(std::string(word).c_str(), nullptr, c_locale);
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
