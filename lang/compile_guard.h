#pragma once
// A compile's stop check, so that --time-limit, Ctrl-C and --max-memory cover the compile too
// (a generated spec can take long and much memory to compile before any limit of the stages
// applies). The front end never looks at clocks or memory itself: the program passes
// a guard, and the parser and lowerer ask it every so often (kGuardEvery tokens or lowering
// steps, and before a file is read), stopping with a located error when it answers.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace lc::lang {

/// Returns why the compile must stop now, or nullopt to go on. `more_bytes`: what the caller
/// is about to allocate (a file's size before it is read; 0 otherwise).
using CompileGuard = std::function<std::optional<std::string>(uint64_t more_bytes)>;

/// How often the parser (tokens taken) and the lowerer (lower() steps) ask the guard.
inline constexpr uint64_t kGuardEvery = 4096;

}  // namespace lc::lang
