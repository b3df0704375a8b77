// Preparation of a tape for the double evaluators: constant pre-loading, sincos fusion,
// product-into-sum fusion, and the slots that certify a sweep finite.

#include "runtime/eval/eval_program.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

namespace lc::runtime {
namespace {

bool allSlotsWrittenOnce(const Tape& tape) {
  std::vector<char> seen(tape.n_slots, 0);
  for (const Instr& ins : tape.code) {
    if (ins.out >= tape.n_slots || seen[ins.out]) return false;
    seen[ins.out] = 1;
  }
  return true;
}

/// Operands at which a non-finite value can vanish (the result may be finite again).
void absorbingOperands(const Instr& ins, std::vector<uint32_t>* out) {
  const uint8_t absorbs = opInfo(ins.op).absorbs;
  if (absorbs & kOperandA) out->push_back(ins.a);
  if (absorbs & kOperandB) out->push_back(ins.b);
  if (absorbs & kOperandC) out->push_back(ins.c);
}

/// Number of readers of every slot (outputs count as readers).
std::vector<uint32_t> useCounts(const Tape& tape) {
  std::vector<uint32_t> uses(tape.n_slots, 0);
  for (const Instr& ins : tape.code) {
    const int n = operandCount(ins.op);
    if (n > 0) ++uses[ins.a];
    if (n > 1) ++uses[ins.b];
    if (n > 2) ++uses[ins.c];
  }
  for (uint32_t o : tape.outputs) uses[o] += 2;  // never fuse an output away
  return uses;
}

/// Builds an EvalProgram in three passes over the tape: which sin/cos pairs and which
/// products to fuse, then the steps, then the check slots.
class ProgramBuilder {
 public:
  ProgramBuilder(const Tape& tape, EvalProgram::Fusion fusion, EvalProgram* program)
      : tape_(tape),
        program_(*program),
        fuse_arithmetic_(fusion != EvalProgram::Fusion::kNone),
        for_gradient_(fusion == EvalProgram::Fusion::kGradient),
        ssa_(allSlotsWrittenOnce(tape)),
        writer_(tape.n_slots, EvalProgram::kNoSlot),
        uses_(useCounts(tape)),
        skip_(tape.code.size(), 0),
        fuse_a_(tape.code.size(), 0),
        fuse_b_(tape.code.size(), 0),
        swap_(tape.code.size(), 0) {
    program_.single_assignment = ssa_;
    for (uint32_t i = 0; i < tape.code.size(); ++i) writer_[tape.code[i].out] = i;
  }

  void build() {
    findSinCosPairs();
    if (for_gradient_) findReaders();
    for (uint32_t i = 0; i < tape_.code.size(); ++i) chooseFusion(i);
    for (uint32_t i = 0; i < tape_.code.size(); ++i) emit(i);
    finishCheckSlots();
  }

 private:
  using Factors = std::pair<uint32_t, uint32_t>;

  // sin(a) and cos(a) of the same slot become one step at the earlier of the two.
  void findSinCosPairs() {
    if (!ssa_) return;
    for (uint32_t i = 0; i < tape_.code.size(); ++i) {
      const Instr& ins = tape_.code[i];
      if (ins.op == Op::kSin) sin_of_.try_emplace(ins.a, i);
      if (ins.op == Op::kCos) cos_of_.try_emplace(ins.a, i);
    }
  }

  void findReaders() {
    readers_.resize(tape_.n_slots);
    for (uint32_t i = 0; i < tape_.code.size(); ++i) {
      const Instr& in = tape_.code[i];
      const int n = operandCount(in.op);
      if (n > 0) readers_[in.a].push_back(i);
      if (n > 1) readers_[in.b].push_back(i);
      if (n > 2) readers_[in.c].push_back(i);
    }
  }

  // A product (for the value evaluator also a square, a * a) is fused into its only reader,
  // an add or sub.
  bool fusible(uint32_t slot) const {
    if (!ssa_ || !fuse_arithmetic_ || uses_[slot] != 1) return false;
    const uint32_t w = writer_[slot];
    return w != EvalProgram::kNoSlot &&
           (tape_.code[w].op == Op::kMul || (!for_gradient_ && tape_.code[w].op == Op::kSqr));
  }

  Factors factors(uint32_t slot) const {
    const Instr& m = tape_.code[writer_[slot]];
    return {m.a, m.op == Op::kSqr ? m.a : m.b};
  }

  // The gradient's reverse sweep adds a product's contributions to its factors' adjoints at
  // the sum's place instead of the product's. That is the same order of additions (the same
  // bits) only if no instruction between the two (but `except`, the sum's other fused
  // product) reads a factor.
  bool quiet(uint32_t product, uint32_t sum, uint32_t except) const {
    if (!for_gradient_) return true;
    const uint32_t w = writer_[product];
    const auto [f1, f2] = factors(product);
    for (uint32_t f : {f1, f2}) {
      for (uint32_t r : readers_[f]) {
        if (r > w && r < sum && r != except) return false;
      }
    }
    return true;
  }

  // Which operands of instruction i (an add, a sub or a negation) are fused products.
  void chooseFusion(uint32_t i) {
    const Instr& in = tape_.code[i];
    if (in.op == Op::kNeg && !for_gradient_ && fusible(in.a) &&
        tape_.code[writer_[in.a]].op == Op::kMul) {
      fuse_a_[i] = 1;  // -(a * b): one step (value programs)
      skip_[writer_[in.a]] = 1;
      return;
    }
    if (in.op != Op::kAdd && in.op != Op::kSub) return;
    bool fa = fusible(in.a), fb = fusible(in.b);
    if (fa && fb && for_gradient_) {
      chooseGradientPair(i, &fa, &fb);
    } else if (for_gradient_) {
      fa = fa && quiet(in.a, i, EvalProgram::kNoSlot);
      fb = fb && quiet(in.b, i, EvalProgram::kNoSlot);
    }
    fuse_a_[i] = fa;
    fuse_b_[i] = fb;
    if (fa) skip_[writer_[in.a]] = 1;
    if (fb) skip_[writer_[in.b]] = 1;
  }

  // Both products of a sum, for the gradient: their contributions are added a's then b's,
  // which is the original order if a's product is the later one or the two share no factor;
  // an add swaps its operands to make it so (a + b is b + a). Otherwise one product at most.
  void chooseGradientPair(uint32_t i, bool* fa, bool* fb) {
    const Instr& in = tape_.code[i];
    const bool both_quiet = quiet(in.a, i, writer_[in.b]) && quiet(in.b, i, writer_[in.a]);
    const auto [a1, a2] = factors(in.a);
    const auto [b1, b2] = factors(in.b);
    const bool disjoint = a1 != b1 && a1 != b2 && a2 != b1 && a2 != b2;
    const bool a_later = writer_[in.a] > writer_[in.b];
    if (both_quiet && (a_later || disjoint)) return;  // in order
    if (both_quiet && in.op == Op::kAdd) {
      swap_[i] = 1;
      return;
    }
    *fa = quiet(in.a, i, EvalProgram::kNoSlot);
    *fb = !*fa && quiet(in.b, i, EvalProgram::kNoSlot);
  }

  void emit(uint32_t i) {
    const Instr& in = tape_.code[i];
    absorbingOperands(in, &program_.check_slots);
    if (in.op == Op::kConst) {
      program_.init_slots[in.out] = tape_.constants.at(in.a);
      return;
    }
    if (skip_[i]) return;
    if (in.op == Op::kVar && ssa_) {
      program_.var_loads.push_back({in.out, in.a});
      return;
    }
    Step st{codeOf(in.op), in.out, in.a, in.b, in.c, 0};
    if (in.op == Op::kSin || in.op == Op::kCos) {
      sinCosStep(i, &st);
    } else if (in.op == Op::kNeg && fuse_a_[i]) {
      const auto [f1, f2] = factors(in.a);
      st = Step{Code::kNegMul, in.out, f1, f2, 0, 0};
    } else if (in.op == Op::kAdd || in.op == Op::kSub) {
      sumStep(i, &st);
    }
    program_.code.push_back(st);
  }

  // The first of a sin/cos pair becomes the pair's sincos step; the second is skipped.
  void sinCosStep(uint32_t i, Step* st) {
    const Instr& in = tape_.code[i];
    auto s = sin_of_.find(in.a);
    auto c = cos_of_.find(in.a);
    if (s == sin_of_.end() || c == cos_of_.end() || (s->second != i && c->second != i)) return;
    skip_[s->second == i ? c->second : s->second] = 1;
    *st =
        Step{Code::kSinCos,          tape_.code[s->second].out, in.a, 0, tape_.code[c->second].out,
             program_.sincos_steps++};
  }

  void sumStep(uint32_t i, Step* st) {
    const Instr& in = tape_.code[i];
    const bool fa = fuse_a_[i], fb = fuse_b_[i];
    Factors ma = fa ? factors(in.a) : Factors{};
    Factors mb = fb ? factors(in.b) : Factors{};
    if (swap_[i]) std::swap(ma, mb);
    const bool add = in.op == Op::kAdd;
    if (fa && fb) {
      *st = Step{
          add ? Code::kDot2 : Code::kDot2Sub, in.out, ma.first, ma.second, mb.first, mb.second};
    } else if (fa) {
      *st = Step{add ? Code::kMulAdd : Code::kMulSub, in.out, ma.first, ma.second, in.b, 0};
    } else if (fb) {
      *st = Step{add ? Code::kMulAdd : Code::kSubMul, in.out, mb.first, mb.second, in.a, 0};
    }
  }

  void finishCheckSlots() {
    std::vector<uint32_t>& check = program_.check_slots;
    for (uint32_t o : tape_.outputs) check.push_back(o);
    // Constant slots need no check unless the constant itself is not finite.
    std::erase_if(check, [&](uint32_t s) {
      const uint32_t w = writer_[s];
      return w != EvalProgram::kNoSlot && tape_.code[w].op == Op::kConst &&
             std::isfinite(program_.init_slots[s]);
    });
    std::sort(check.begin(), check.end());
    check.erase(std::unique(check.begin(), check.end()), check.end());
  }

  const Tape& tape_;
  EvalProgram& program_;
  const bool fuse_arithmetic_, for_gradient_, ssa_;
  std::vector<uint32_t> writer_;  ///< per slot: the instruction writing it (the last)
  const std::vector<uint32_t> uses_;
  std::unordered_map<uint32_t, uint32_t> sin_of_, cos_of_;  ///< argument slot -> instruction
  std::vector<std::vector<uint32_t>> readers_;  ///< per slot, for the gradient's order test
  /// Per instruction: fused into a later step; operand a, b a fused product; swap a and b.
  std::vector<char> skip_, fuse_a_, fuse_b_, swap_;
};

}  // namespace

EvalProgram::EvalProgram(const Tape& tape, Fusion fusion) : init_slots(tape.n_slots, 0.0) {
  ProgramBuilder(tape, fusion, this).build();
}

}  // namespace lc::runtime
