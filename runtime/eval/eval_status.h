#pragma once
// The status of a point evaluation (value or gradient) and how the evaluators find it: a fast
// test of the check slots after the sweep, then, only when one is not finite, a reference sweep
// in tape order that names the first bad instruction.

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "ir/tape.h"

namespace lc::runtime {

/// Outcome of a point evaluation: the first instruction (in tape order) whose result was NaN or
/// +-infinity where its inputs were finite, so the caller can name tape.origins[...] in a
/// diagnostic. kGate's -inf is a value, not an error, and so is anything computed only for the
/// branch a select or gate does not take at this point.
struct EvalStatus {
  uint32_t bad_instr = 0;  ///< valid when !ok
  bool ok = true;
  /// Valid when !ok: the bad instruction's operands lie in its domain, so its non-finite
  /// result is a double overflow (a real number too large for a double, e.g. 1e308 * 10),
  /// not an undefined value. Such a point is no evidence about the task either way.
  bool overflow = false;
};

/// True if any listed slot is +-inf or NaN.
inline bool anyNonFinite(const double* s, const std::vector<uint32_t>& slots) {
  bool bad = false;
  for (uint32_t i : slots) bad |= !std::isfinite(s[i]);
  return bad;
}

/// Reference sweep in tape order, unfused, then the first instruction whose result is NaN or
/// +-inf while its operands are finite, among those the roots depend on at this point: the
/// branch a select or gate does not take may be undefined there (`if x <= 0 then sqrt(-x)
/// else sqrt(x)`), which is no error. kGate's -inf ("constraint fails") is a value. Only run
/// after the fast sweep saw a non-finite value. `s`: n_slots values, constants filled in;
/// `live` is per-slot scratch (n_slots).
EvalStatus locateBadInstruction(const Tape& tape, double* s, const double* x,
                                std::span<const uint32_t> roots, std::vector<char>& live);

}  // namespace lc::runtime
