// The one exception type of posebench. Its kind tells the CLI how to exit: bad input from the user
// (a config key, a file, a flag) exits 2; an internal failure exits 1. Messages name the offending
// file or key first, "<file or key>: <what is wrong>", so that they fit on one line.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "core/strings.h"

namespace posebench::core {

enum class ErrorKind {
  kBadInput,  // The caller's input is wrong: exit code 2.
  kInternal,  // posebench failed (a bug, or the system refused): exit code 1.
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}

  ErrorKind kind() const { return kind_; }

  // "where: what", e.g. BadInput("config.yaml: camera.fx", "must be positive").
  static Error BadInput(std::string_view where, std::string_view what) {
    return Error(ErrorKind::kBadInput, StrCat(where, ": ", what));
  }
  static Error Internal(std::string_view what) {
    return Error(ErrorKind::kInternal, std::string(what));
  }

 private:
  ErrorKind kind_;
};

// Process exit status for an error of this kind: 2 for bad input, 1 otherwise.
inline int ExitCodeFor(ErrorKind kind) {
  return kind == ErrorKind::kBadInput ? 2 : 1;
}

}  // namespace posebench::core

// Checks an internal invariant; on failure throws an internal Error naming the source location.
// Not for validating user input: use Error::BadInput for that.
#define POSEBENCH_CHECK(condition)                                            \
  do {                                                                        \
    if (!(condition)) {                                                       \
      throw ::posebench::core::Error::Internal(::posebench::core::StrCat(     \
          __FILE__, ":", __LINE__, ": internal check failed: ", #condition)); \
    }                                                                         \
  } while (false)
