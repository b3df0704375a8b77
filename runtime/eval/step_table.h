#pragma once
// The double evaluators' step codes: the tape's ops (ir/op_table.h, the same rows), then the
// fused forms the program builder makes (eval_program.h), each with a row of its own beside
// the op table, so that every pass reads a code's operand count and name from one place.

#include <cstdint>

#include "ir/op_table.h"

namespace lc::runtime {

struct StepInfo {
  const char* name = "";  ///< lowercase mnemonic for listings ("add", "muladd", ...)
  int arity = 0;          ///< slots read: a, then b, c, d (a kVar step reads x[a], kConst none)
  bool writes_c = false;  ///< also writes slot c (sincos: its cosine)
};

// clang-format off
/// X(enumerator, StepInfo field initialisers...): the fused codes, after the ops.
#define LC_FUSED_CODES(X)                                                                          \
  X(kSinCos,  .name = "sincos", .arity = 1, .writes_c = true)   /* sin(s[a]), s[c] = cos(s[a]) */  \
  X(kMulAdd,  .name = "muladd", .arity = 3)                      /* s[a] * s[b] + s[c]          */ \
  X(kMulSub,  .name = "mulsub", .arity = 3)                      /* s[a] * s[b] - s[c]          */ \
  X(kSubMul,  .name = "submul", .arity = 3)                      /* s[c] - s[a] * s[b]          */ \
  X(kDot2,    .name = "dot2", .arity = 4)                        /* s[a] * s[b] + s[c] * s[d]   */ \
  X(kDot2Sub, .name = "dot2sub", .arity = 4)                     /* s[a] * s[b] - s[c] * s[d]   */ \
  X(kNegMul,  .name = "negmul", .arity = 2)                      /* -(s[a] * s[b])              */
// clang-format on

/// Step opcodes: the tape's Op values, then the fused forms. A kSinCos step's d numbers its
/// table in a SinCosMemo.
enum class Code : uint8_t {
#define LC_CODE_ENUMERATOR(code, ...) code,
  LC_IR_OPS(LC_CODE_ENUMERATOR) LC_FUSED_CODES(LC_CODE_ENUMERATOR)
#undef LC_CODE_ENUMERATOR
};
static_assert(static_cast<int>(Code::kSinCos) == kOpCount);

inline constexpr StepInfo kStepTable[] = {
#define LC_OP_STEP_ROW(op, ...) StepInfo{opName(Op::op), operandCount(Op::op)},
#define LC_FUSED_STEP_ROW(code, ...) StepInfo{__VA_ARGS__},
    LC_IR_OPS(LC_OP_STEP_ROW) LC_FUSED_CODES(LC_FUSED_STEP_ROW)
#undef LC_FUSED_STEP_ROW
#undef LC_OP_STEP_ROW
};
inline constexpr int kCodeCount = static_cast<int>(sizeof kStepTable / sizeof kStepTable[0]);

constexpr Code codeOf(Op op) { return static_cast<Code>(op); }
/// True for the codes that are tape ops (opOf is then their Op).
constexpr bool isOpCode(Code code) { return static_cast<int>(code) < kOpCount; }
constexpr Op opOf(Code code) { return static_cast<Op>(code); }
constexpr const StepInfo& stepInfo(Code code) { return kStepTable[static_cast<uint8_t>(code)]; }
/// Slots a step reads: a, then b, c, d.
constexpr int stepOperandCount(Code code) { return stepInfo(code).arity; }
constexpr const char* stepName(Code code) { return stepInfo(code).name; }

/// X(code, ...) for every step code, in enum order (the switches that call one body per code).
#define LC_STEP_CODES(X) LC_IR_OPS(X) LC_FUSED_CODES(X)

}  // namespace lc::runtime
