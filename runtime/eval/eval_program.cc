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

}  // namespace

EvalProgram::EvalProgram(const Tape& tape, Fusion fusion) : init_slots(tape.n_slots, 0.0) {
  const bool fuse_arithmetic = fusion != Fusion::kNone;
  const bool for_gradient = fusion == Fusion::kGradient;
  const bool ssa = allSlotsWrittenOnce(tape);
  single_assignment = ssa;
  std::vector<uint32_t> writer(tape.n_slots, kNoSlot);
  for (uint32_t i = 0; i < tape.code.size(); ++i) writer[tape.code[i].out] = i;
  const std::vector<uint32_t> uses = useCounts(tape);
  // sin(a) and cos(a) of the same slot become one step at the earlier of the two.
  std::unordered_map<uint32_t, uint32_t> sin_of, cos_of;  // argument slot -> instruction
  if (ssa) {
    for (uint32_t i = 0; i < tape.code.size(); ++i) {
      const Instr& ins = tape.code[i];
      if (ins.op == Op::kSin) sin_of.try_emplace(ins.a, i);
      if (ins.op == Op::kCos) cos_of.try_emplace(ins.a, i);
    }
  }
  // A product (for the value evaluator also a square, a * a) is fused into its only reader,
  // an add or sub.
  auto fusible = [&](uint32_t slot) {
    if (!ssa || !fuse_arithmetic || uses[slot] != 1) return false;
    const uint32_t w = writer[slot];
    return w != kNoSlot &&
           (tape.code[w].op == Op::kMul || (!for_gradient && tape.code[w].op == Op::kSqr));
  };
  // The factors of a fusible product.
  auto factors = [&](uint32_t slot) {
    const Instr& m = tape.code[writer[slot]];
    return std::pair<uint32_t, uint32_t>{m.a, m.op == Op::kSqr ? m.a : m.b};
  };
  // The gradient's reverse sweep adds a product's contributions to its factors' adjoints at
  // the sum's place instead of the product's. That is the same order of additions (the same
  // bits) only if no instruction between the two (but `except`, the sum's other fused product)
  // reads a factor.
  std::vector<std::vector<uint32_t>> readers(for_gradient ? tape.n_slots : 0);
  if (for_gradient) {
    for (uint32_t i = 0; i < tape.code.size(); ++i) {
      const Instr& in = tape.code[i];
      const int n = operandCount(in.op);
      if (n > 0) readers[in.a].push_back(i);
      if (n > 1) readers[in.b].push_back(i);
      if (n > 2) readers[in.c].push_back(i);
    }
  }
  auto quiet = [&](uint32_t product, uint32_t sum, uint32_t except) {
    if (!for_gradient) return true;
    const uint32_t w = writer[product];
    const auto [f1, f2] = factors(product);
    for (uint32_t f : {f1, f2}) {
      for (uint32_t r : readers[f]) {
        if (r > w && r < sum && r != except) return false;
      }
    }
    return true;
  };
  // Which operands of each add/sub (and of each negation) are fused. Both products of a sum:
  // their contributions are added a's then b's, which is the original order if a's product is
  // the later one or the two share no factor; an add swaps its operands to make it so
  // (a + b is b + a).
  std::vector<char> skip(tape.code.size(), 0), fuse_a(tape.code.size(), 0), fuse_b(tape.code.size(), 0),
      swap(tape.code.size(), 0);
  for (uint32_t i = 0; i < tape.code.size(); ++i) {
    const Instr& in = tape.code[i];
    if (in.op == Op::kNeg && !for_gradient && fusible(in.a) && tape.code[writer[in.a]].op == Op::kMul) {
      fuse_a[i] = 1;  // -(a * b): one step (value programs)
      skip[writer[in.a]] = 1;
      continue;
    }
    if (in.op != Op::kAdd && in.op != Op::kSub) continue;
    bool fa = fusible(in.a), fb = fusible(in.b);
    if (fa && fb && for_gradient) {
      const bool both_quiet = quiet(in.a, i, writer[in.b]) && quiet(in.b, i, writer[in.a]);
      const auto [a1, a2] = factors(in.a);
      const auto [b1, b2] = factors(in.b);
      const bool disjoint = a1 != b1 && a1 != b2 && a2 != b1 && a2 != b2;
      const bool a_later = writer[in.a] > writer[in.b];
      if (both_quiet && (a_later || disjoint)) {
        // in order
      } else if (both_quiet && in.op == Op::kAdd) {
        swap[i] = 1;
      } else {
        fa = quiet(in.a, i, kNoSlot);
        fb = !fa && quiet(in.b, i, kNoSlot);
      }
    } else if (for_gradient) {
      fa = fa && quiet(in.a, i, kNoSlot);
      fb = fb && quiet(in.b, i, kNoSlot);
    }
    fuse_a[i] = fa;
    fuse_b[i] = fb;
    if (fa) skip[writer[in.a]] = 1;
    if (fb) skip[writer[in.b]] = 1;
  }
  for (uint32_t i = 0; i < tape.code.size(); ++i) {
    const Instr& in = tape.code[i];
    absorbingOperands(in, &check_slots);
    if (in.op == Op::kConst) {
      init_slots[in.out] = tape.constants.at(in.a);
      continue;
    }
    if (skip[i]) continue;
    if (in.op == Op::kVar && ssa) {
      var_loads.push_back({in.out, in.a});
      continue;
    }
    Step st{codeOf(in.op), in.out, in.a, in.b, in.c, 0};
    if (in.op == Op::kSin || in.op == Op::kCos) {
      auto s = sin_of.find(in.a);
      auto c = cos_of.find(in.a);
      if (s != sin_of.end() && c != cos_of.end() && (s->second == i || c->second == i)) {
        skip[s->second == i ? c->second : s->second] = 1;
        st = Step{Code::kSinCos, tape.code[s->second].out, in.a, 0, tape.code[c->second].out,
                  sincos_steps++};
      }
    } else if (in.op == Op::kNeg && fuse_a[i]) {
      const auto [f1, f2] = factors(in.a);
      st = Step{Code::kNegMul, in.out, f1, f2, 0, 0};
    } else if (in.op == Op::kAdd || in.op == Op::kSub) {
      const bool fa = fuse_a[i], fb = fuse_b[i];
      auto ma = fa ? factors(in.a) : std::pair<uint32_t, uint32_t>{};
      auto mb = fb ? factors(in.b) : std::pair<uint32_t, uint32_t>{};
      if (swap[i]) std::swap(ma, mb);
      const bool add = in.op == Op::kAdd;
      if (fa && fb) {
        st = Step{add ? Code::kDot2 : Code::kDot2Sub, in.out, ma.first, ma.second, mb.first, mb.second};
      } else if (fa) {
        st = Step{add ? Code::kMulAdd : Code::kMulSub, in.out, ma.first, ma.second, in.b, 0};
      } else if (fb) {
        st = Step{add ? Code::kMulAdd : Code::kSubMul, in.out, mb.first, mb.second, in.a, 0};
      }
    }
    code.push_back(st);
  }
  for (uint32_t o : tape.outputs) check_slots.push_back(o);
  // Constant slots need no check unless the constant itself is not finite.
  std::erase_if(check_slots, [&](uint32_t s) {
    const uint32_t w = writer[s];
    return w != kNoSlot && tape.code[w].op == Op::kConst && std::isfinite(init_slots[s]);
  });
  std::sort(check_slots.begin(), check_slots.end());
  check_slots.erase(std::unique(check_slots.begin(), check_slots.end()), check_slots.end());
}

}  // namespace lc::runtime
