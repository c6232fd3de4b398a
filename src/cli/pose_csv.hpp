#pragma once
/// @file pose_csv.hpp
/// Reading the comma-separated number files of the CLI (FORMATS.md): one record per line,
/// numbers separated by commas, lines starting with `#` and blank lines skipped, Windows line
/// ends (CRLF) tolerated. Every error names the file and the line.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <cdist/error.hpp>
#include <cdist/pose.hpp>

namespace cdist::cli {

/// What a field reads as (parseNumber).
enum class NumberField {
  Number,      ///< a finite double
  NotANumber,  ///< not a decimal number as a whole (e.g. "abc", "1 2", "0x1", "", "+-1")
  NonFinite,   ///< a number, but NaN or infinite ("nan", "inf", "1e999")
};

/// Reads one number, the way every number of the CLI is read (docs/cli.md): a decimal
/// floating-point number in the C locale (an optional sign, digits, an optional fraction and
/// exponent; no hexadecimal), the whole field, rounded to the nearest double as IEEE does —
/// a number below the double range (1e-400) is 0, a subnormal one (1e-320) is itself, one
/// above it (1e999) is infinite. Used by the CSV reader and for the joint vectors of
/// `--from`/`--to`, so that a number means the same thing everywhere.
/// @param[in]  field  the text, already trimmed (trimField)
/// @param[out] value  the number, when the result is not NotANumber
NumberField parseNumber(const std::string& field, double& value);

/// `s` without the spaces, tabs, carriage returns, vertical tabs and form feeds around it.
std::string trimField(const std::string& s);

/// The comma-separated numbers of `text`, each field trimmed and read by parseNumber (the one
/// loop of the CSV reader and of `--from`/`--to`). A field that is not a number throws
/// `not_a_number`, one that is NaN or infinite NonFiniteValue; the message is
/// `describe(index, quoted field)` (1-based index) followed by "is not a number" resp. "is NaN
/// or infinite".
std::vector<double> parseNumberList(const std::string& text, ErrorCode not_a_number,
                                    const std::function<std::string(std::size_t, const std::string&)>& describe);

/// One data line of a numeric CSV file.
struct CsvRow {
  std::size_t line = 0;         ///< 1-based line number in the file
  std::vector<double> values;   ///< the numbers, all finite
};

/// Reads a numeric CSV file whose every data line holds exactly `fields` numbers (each field
/// trimmed, then read by parseNumber).
/// @param[in] path    the file
/// @param[in] fields  the required number of comma-separated numbers per line
/// @param[in] what    what one line holds, for error messages (e.g. "a pose pair")
/// @throws Error FileNotFound (cannot open), UnreadableFile (a field is not a number, or a
///         line has the wrong number of fields), NonFiniteValue (NaN or infinite);
///         each message is "<path>:<line>: ...".
std::vector<CsvRow> readNumericCsv(const std::string& path, std::size_t fields, const std::string& what);

/// A pair of configurations q0, q1 read from one line of a PAIRS.csv file.
struct PosePair {
  Pose q0;               ///< first configuration
  Pose q1;               ///< second configuration
  std::size_t line = 0;  ///< 1-based line number in the file, for messages
};

/// Reads a PAIRS.csv file (FORMATS.md): 14 numbers per line, the pose q0 `x,y,z,qw,qx,qy,qz`
/// then the pose q1. Quaternions are normalised (cdist::makePose), after scaling by their
/// largest component so that no length between the smallest subnormal and the largest double
/// overflows or underflows.
/// @throws Error as readNumericCsv; InvalidArgument for a zero quaternion or a file without
///         any pose pair; every message names the file and (where there is one) the line.
std::vector<PosePair> readPosePairs(const std::string& path);

}  // namespace cdist::cli
