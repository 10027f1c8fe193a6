#include "benchmarks/internal/report_text.h"

#include <cmath>
#include <cstdio>

#include "core/strings.h"

namespace posebench::benchmarks::internal {

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string FormatNumber(double value, int digits) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string FormatEstimate(const metrics::Estimate& estimate) {
  return core::StrCat(FormatNumber(estimate.value), " [", FormatNumber(estimate.ci_low), ", ",
                      FormatNumber(estimate.ci_high), "]");
}

}  // namespace posebench::benchmarks::internal
