#pragma once
// The flat tape: the compiled form of every expression in a spec (CasADi SXFunction layout).
// The front end (lang/dag.h) hash-conses a scalar DAG and flattens it here in dependency
// order; every evaluator (value, gradient, interval; runtime/eval/tape_eval.h) is a walk over the
// same arrays. Variables are the task joints in radians, x[0..n_vars).

#include <cstdint>
#include <string>
#include <vector>

#include "ir/op_table.h"

namespace lc::runtime {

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
  std::vector<uint32_t> origin;  ///< per instruction: index into origins, or kNoOrigin
  std::vector<Origin> origins;
  std::vector<uint32_t> outputs;  ///< slot of each output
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
