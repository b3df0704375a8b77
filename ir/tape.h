#pragma once
// The flat tape: the compiled form of every expression in a spec (CasADi SXFunction layout).
// The front end (lang/dag.h) hash-conses a scalar DAG and flattens it here in dependency
// order; every evaluator (value, gradient, interval; runtime/tape_eval.h) is a walk over the
// same arrays. Variables are the task joints in radians, x[0..n_vars).

#include <cstdint>
#include <string>
#include <vector>

namespace lc::runtime {

/// One scalar operation. Operands are slot indices unless noted.
enum class Op : uint8_t {
  kConst,   ///< out = constants[a]
  kVar,     ///< out = x[a]
  kAdd,     ///< out = s[a] + s[b]
  kSub,     ///< out = s[a] - s[b]
  kMul,     ///< out = s[a] * s[b]
  kDiv,     ///< out = s[a] / s[b]
  kNeg,     ///< out = -s[a]
  kSqr,     ///< out = s[a]^2
  kPowInt,  ///< out = s[a]^n, n = static_cast<int32_t>(b)
  kPow,     ///< out = s[a]^s[b], defined for s[a] > 0 (or s[a] == 0, s[b] > 0)
  kSqrt,    ///< out = sqrt(s[a]), domain s[a] >= 0
  kExp,
  kLog,     ///< domain s[a] > 0
  kSin,
  kCos,
  kTan,
  kAsin,    ///< domain [-1, 1]
  kAcos,    ///< domain [-1, 1]
  kAtan,
  kAtan2,   ///< out = atan2(s[a], s[b]) (y, x)
  kAbs,
  kMin,
  kMax,
  kSelect,  ///< out = s[a] <= 0 ? s[b] : s[c]   (if-then-else; condition as h <= 0)
  kGate,    ///< out = s[a] <= 0 ? s[b] : -inf   (utility of a constraint that holds or fails)
};

/// Number of slot operands an op reads (0, 1, 2 or 3).
int operandCount(Op op);
/// Lowercase mnemonic for dumps ("add", "sin", ...).
const char* opName(Op op);

/// One instruction. `out` is the slot written; with the front end's emitter out == index.
/// `c` is used by kSelect only.
struct Instr {
  Op op;
  uint32_t out;
  uint32_t a;
  uint32_t b;
  uint32_t c;
};

/// Where an instruction came from, for runtime diagnostics (NaN, domain errors). Pre-rendered
/// by the front end: the runtime never sees source text.
struct Origin {
  std::string where;  ///< "specs/arm.lc:12:9"
  std::string what;   ///< the source expression, e.g. "sqrt(r - 1)"
};

inline constexpr uint32_t kNoOrigin = 0xffffffffu;

struct Tape {
  uint32_t n_vars = 0;
  uint32_t n_slots = 0;
  std::vector<Instr> code;
  std::vector<double> constants;
  std::vector<uint32_t> origin;        ///< per instruction: index into origins, or kNoOrigin
  std::vector<Origin> origins;
  std::vector<uint32_t> outputs;       ///< slot of each output
  std::vector<std::string> output_names;
  std::vector<std::string> var_names;  ///< "q[1]", ... for dumps

  /// Index of the output called `name`, or -1.
  int outputIndex(const std::string& name) const;
  /// A tape computing only the given outputs (in that order), dead code removed.
  Tape extract(const std::vector<uint32_t>& output_indices) const;
  /// Human-readable listing: one instruction per line, constants, outputs (--dump-tape).
  std::string dump() const;
};

}  // namespace lc::runtime
