// CLI11 validators with short messages. CLI11's own PositiveNumber / NonNegativeNumber print their
// range ("not in range 0.000000 to 1797...", DBL_MAX in full) for a value that is not a number.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace posebench::cli {

// A number > 0 (or >= 0 when `allow_zero`); the message names the offending value.
inline CLI::Validator NumberAbove0(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        if (allow_zero ? !(value >= 0) : !(value > 0))
          return "'" + text + (allow_zero ? "' is negative" : "' is not positive");
        return {};
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}
inline CLI::Validator PositiveNumber() {
  return NumberAbove0(false);
}
inline CLI::Validator NonNegativeNumber() {
  return NumberAbove0(true);
}

}  // namespace posebench::cli
