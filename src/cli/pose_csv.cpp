// Numeric CSV and pose-pair files of the CLI (FORMATS.md "Poses", "cdist disp").
#include "pose_csv.hpp"

#include <cdist/error.hpp>
#include <cdist/text_file.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "quote.hpp"

namespace cdist::cli {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string location(const std::string& path, std::size_t line) { return path + ":" + std::to_string(line) + ": "; }

// The pose of v[0..6]. makePose normalises the quaternion by its Euclidean norm, which
// overflows for components of about 1e154 and more (the rotation would silently become the
// identity) and is called zero below 1e-150 (a valid direction rejected); such a quaternion is
// first divided by its largest |component|, which brings the norm into [1, 2]. Others are
// passed unchanged, so that the CLI computes bit for bit what the library does.
Pose poseOf(const double* v) {
  double q[4] = {v[3], v[4], v[5], v[6]};
  double largest = 0.0;
  for (double c : q) largest = std::max(largest, std::abs(c));
  if (largest > 0.0 && std::isfinite(largest) && (largest > 1e100 || largest < 1e-100))
    for (double& c : q) c /= largest;
  return makePose(Vec3(v[0], v[1], v[2]), q[0], q[1], q[2], q[3]);
}

}  // namespace

std::string trimField(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && isSpace(s[b])) ++b;
  while (e > b && isSpace(s[e - 1])) --e;
  return s.substr(b, e - b);
}

NumberField parseNumber(const std::string& field, double& value) {
  // std::from_chars reads the C locale's decimal numbers whatever the global locale, and no
  // hexadecimal ("0x1") unlike strtod; "inf", "nan" and "nan(...)" are read and then reported
  // as not finite.
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars does not accept a leading '+'
  if (begin == end || *begin == '+' || (*begin == '-' && field[0] == '+')) return NumberField::NotANumber;  // "+-1", "++1"
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range)) return NumberField::NotANumber;
  // ERANGE leaves `value` unset: strtod gives what IEEE rounding does, ±HUGE_VAL for a number
  // too large (1e999: not finite) and 0 or a subnormal for one too small (1e-400, 1e-320).
  if (ec == std::errc::result_out_of_range) value = std::strtod(std::string(begin, end).c_str(), nullptr);
  return std::isfinite(value) ? NumberField::Number : NumberField::NonFinite;
}

std::vector<double> parseNumberList(const std::string& text, ErrorCode not_a_number,
                                    const std::function<std::string(std::size_t, const std::string&)>& describe) {
  std::vector<double> values;
  std::size_t start = 0;
  for (std::size_t index = 1;; ++index) {
    const std::size_t comma = text.find(',', start);
    const std::string field = trimField(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    double value = 0.0;
    const NumberField kind = parseNumber(field, value);
    if (kind == NumberField::NotANumber) throw Error(not_a_number, describe(index, quoted(field)) + " is not a number");
    if (kind == NumberField::NonFinite)
      throw Error(ErrorCode::NonFiniteValue, describe(index, quoted(field)) + " is NaN or infinite");
    values.push_back(value);
    if (comma == std::string::npos) return values;
    start = comma + 1;
  }
}

std::vector<CsvRow> readNumericCsv(const std::string& path, std::size_t fields, const std::string& what) {
  std::ifstream in = openInputFile(path, "file", true);  // a pipe streams line by line; a device is refused

  std::vector<CsvRow> rows;
  std::string raw;
  for (std::size_t line = 1; std::getline(in, raw); ++line) {
    if (line == 1 && raw.rfind("\xEF\xBB\xBF", 0) == 0) raw.erase(0, 3);  // UTF-8 byte-order mark
    const std::string text = trimField(raw);
    if (text.empty() || text[0] == '#') continue;
    if (text.find('\r') != std::string::npos)
      throw Error(ErrorCode::UnreadableFile, location(path, line) +
                                                 "a carriage return inside the line (lines must end with LF or CRLF, "
                                                 "not with a lone CR)");

    CsvRow row;
    row.line = line;
    row.values = parseNumberList(text, ErrorCode::UnreadableFile, [&](std::size_t index, const std::string& field) {
      return location(path, line) + "field " + std::to_string(index) + " (" + field + ")";
    });
    if (row.values.size() != fields)
      throw Error(ErrorCode::UnreadableFile, location(path, line) + "expected " + std::to_string(fields) +
                                                 " comma-separated numbers (" + what + "), found " +
                                                 std::to_string(row.values.size()));
    rows.push_back(std::move(row));
  }
  if (in.bad()) throw Error(ErrorCode::UnreadableFile, path + ": read error");
  return rows;
}

std::vector<PosePair> readPosePairs(const std::string& path) {
  const std::vector<CsvRow> rows = readNumericCsv(path, 14, "a pose pair: x,y,z,qw,qx,qy,qz of q0 then of q1");
  std::vector<PosePair> pairs;
  pairs.reserve(rows.size());
  for (const CsvRow& row : rows) {
    PosePair pair;
    pair.line = row.line;
    for (int k = 0; k < 2; ++k) {
      try {
        (k == 0 ? pair.q0 : pair.q1) = poseOf(row.values.data() + 7 * k);
      } catch (const Error& e) {
        throw Error(e.code(), location(path, row.line) + (k == 0 ? "q0: " : "q1: ") + e.what());
      }
    }
    pairs.push_back(pair);
  }
  return pairs;
}

}  // namespace cdist::cli
