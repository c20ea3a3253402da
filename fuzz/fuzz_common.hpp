// fuzz/fuzz_common.hpp: what every fuzz target shares: the contract violations they report.
// A target may see only the documented exceptions (crush::input_error from a reader,
// crush::invalid_argument or crush::numerical_error from a computation); anything else escapes to
// libFuzzer as an uncaught exception, and a broken promise on a result calls fail(), which aborts.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace crush::fuzz {

/// Reports a broken promise (a reader accepted what it must refuse, a NaN escaped...) and aborts,
/// so that libFuzzer saves the input as a crash.
[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "crush fuzz: contract violated: %s\n", what);
  std::abort();
}

inline void require(bool ok, const char* what) {
  if (!ok) fail(what);
}

}  // namespace crush::fuzz
