#pragma once
// Internal to the CLI: numeric option values read as every number of the CLI is read.
//
// CLI11 converts option values with its own rules: hexadecimal ("--tolerance 0x10" was 16),
// a leading space but not a trailing one, and integers in its own bases. The CSV reader and
// the joint vectors read decimal numbers only (parseNumber, docs/cli.md), so an option's value
// could mean something a pose file would refuse. These transforms read the value that way and
// hand CLI11 a canonical text that it converts to the same number.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "pose_csv.hpp"

namespace cdist::cli {

/// A finite decimal number (parseNumber on the trimmed value); rewritten exactly ("%.17g").
inline CLI::Validator decimalNumber() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        double x = 0.0;
        switch (parseNumber(trimField(value), x)) {
          case NumberField::NotANumber: return "\"" + value + "\" is not a decimal number";
          case NumberField::NonFinite: return "\"" + value + "\" is NaN or infinite";
          case NumberField::Number: break;
        }
        char text[32];
        std::snprintf(text, sizeof text, "%.17g", x);
        value = text;
        return {};
      },
      "", "decimal number");
}

/// A decimal integer: an optional sign and the digits 0–9 only (no exponent, no fraction, no
/// base prefix; leading zeros are decimal, "010" is ten); rewritten without leading zeros.
/// Its range is the option's own check.
inline CLI::Validator decimalInteger() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        const std::string field = trimField(value);
        std::size_t i = field.empty() || (field[0] != '+' && field[0] != '-') ? 0 : 1;
        const std::string sign = i == 1 && field[0] == '-' ? "-" : "";
        if (i == field.size()) return "\"" + value + "\" is not a decimal integer";
        for (std::size_t j = i; j < field.size(); ++j)
          if (field[j] < '0' || field[j] > '9') return "\"" + value + "\" is not a decimal integer";
        while (i + 1 < field.size() && field[i] == '0') ++i;
        value = sign + field.substr(i);
        return {};
      },
      "", "decimal integer");
}

}  // namespace cdist::cli
