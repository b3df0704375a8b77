#pragma once
// Internal invariants: LC_CHECK(condition, what) states something that holds unless lcrun has
// a bug. When it does not hold, the check prints where and what broke
//
//   internal error: ir/tape.cc:48: check 'k < outputs.size()' failed: output index out of range
//
// to stderr and ends the process through the program's handler (lcrun: remove its temporary
// files, exit status 3, as for an unexpected exception), or std::abort() where none is
// installed (unit tests, fuzzers). `what` is evaluated only on failure. Recoverable failures
// (bad input, resource limits, solver outcomes) are values, never checks.

#include <string_view>

namespace lc {

/// Runs after the message is printed, on whichever thread failed; must not return (if it
/// does, the process aborts).
using CheckFailureHandler = void (*)();
/// Installs the handler (lcrun's command line); nullptr restores std::abort().
void setCheckFailureHandler(CheckFailureHandler handler);

/// Prints the failure and ends the process: LC_CHECK's slow path.
[[noreturn]] void checkFailed(const char* file, int line, const char* condition,
                              std::string_view what);

}  // namespace lc

#define LC_CHECK(condition, what) \
  ((condition) ? static_cast<void>(0) : ::lc::checkFailed(__FILE__, __LINE__, #condition, (what)))
