#pragma once
// The built-in functions of the .lc language: one table that the compiler uses for arity
// checks and "did you mean" candidates, and that docs/language.md documents row by row
// (name, signature, domain, units, description). The lowering of each entry is in
// lang/lower_call.cc.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace lc::lang {

enum class BuiltinId : uint8_t {
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kAtan2,
  kSqrt,
  kExp,
  kLog,
  kAbs,
  kMin,
  kMax,
  kNorm,
  kDot,
  kCross,
  kPosition,
  kFrame,
  kXOf,
  kYOf,
  kZOf,
  kRotation,
  kAxis,
  kAngleBetween,
  kSegmentDistance,
  kSegmentsDistance,
  kMaxOverQ,
  kMinOverQ,
};

struct Builtin {
  BuiltinId id;
  const char* name;
  int min_args;
  int max_args;           ///< -1: any number >= min_args
  const char* signature;  ///< "atan2(y, x)"
  const char* shapes;     ///< argument and result shapes
  const char* domain;     ///< where it is defined ("all reals", "x >= 0")
  const char* units;      ///< unit rule (see lang/value.h)
  const char* doc;        ///< one-line description
};

/// All built-ins, in documentation order.
std::span<const Builtin> builtins();
/// The built-in called `name`, or nullptr.
const Builtin* findBuiltin(std::string_view name);
/// "1 argument", "2 arguments", "at least 2 arguments", "1 or 2 arguments".
std::string arityPhrase(const Builtin& b);

}  // namespace lc::lang
