// Threaded code for the value evaluator: the order of the steps and each step's handler.

#include "runtime/eval/threaded_program.h"

#include <array>
#include <functional>
#include <queue>

namespace lc::runtime {
namespace {

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

bool readsSlot(const Step& st, uint32_t slot) {
  const uint32_t operands[4] = {st.a, st.b, st.c, st.d};
  const int n = stepOperandCount(st.op);
  for (int k = 0; k < n; ++k) {
    if (operands[k] == slot) return true;
  }
  return false;
}

/// The steps in an order that puts more of them right after the step whose result they
/// read: list scheduling that emits, after each step, the first (in the program's order) of
/// its readers whose operands are all computed, and otherwise the first step whose operands
/// are. Sincos steps keep their order among the others, so that their latency overlaps the
/// arithmetic around them (docs/benchmarks.md, "Tape evaluation").
std::vector<Step> chainOrder(const std::vector<Step>& code, uint32_t n_slots) {
  const std::size_t n = code.size();
  std::vector<std::size_t> producer(n_slots, kNone);
  std::vector<uint32_t> waiting(n, 0);               // producers not emitted yet
  std::vector<std::vector<std::size_t>> readers(n);  // in program order, each once
  for (std::size_t k = 0; k < n; ++k) {
    const Step& st = code[k];
    const uint32_t operands[4] = {st.a, st.b, st.c, st.d};
    for (int i = 0; i < stepOperandCount(st.op); ++i) {
      const std::size_t p = operands[i] < n_slots ? producer[operands[i]] : kNone;
      if (p == kNone) continue;  // a constant or a variable: there before the steps
      if (!readers[p].empty() && readers[p].back() == k) continue;  // read twice
      readers[p].push_back(k);
      ++waiting[k];
    }
    producer[st.out] = k;
    if (stepInfo(st.op).writes_c) producer[st.c] = k;
  }
  std::priority_queue<std::size_t, std::vector<std::size_t>, std::greater<>> ready;
  for (std::size_t k = 0; k < n; ++k) {
    if (waiting[k] == 0) ready.push(k);
  }
  std::vector<char> done(n, 0);
  std::vector<Step> order;
  order.reserve(n);
  std::size_t last = kNone;
  while (order.size() < n) {
    std::size_t pick = kNone;
    if (last != kNone) {
      for (std::size_t r : readers[last]) {
        if (!done[r] && waiting[r] == 0) {
          pick = r;
          break;
        }
      }
    }
    if (pick == kNone) {
      while (done[ready.top()]) ready.pop();  // emitted earlier as a reader
      pick = ready.top();
    }
    done[pick] = 1;
    order.push_back(code[pick]);
    for (std::size_t r : readers[pick]) {
      if (--waiting[r] == 0) ready.push(r);
    }
    last = pick;
  }
  return order;
}

/// Every code's first handler: its register handlers' (operands from their slots), or the
/// handler of the steps that keep nothing in the register.
constexpr std::array<uint8_t, kCodeCount> baseHandlers() {
  std::array<uint8_t, kCodeCount> base{};
  base.fill(kHOther);
#define LC_BASE_HANDLER(code) base[static_cast<uint8_t>(Code::code)] = kH##code;
  LC_REGISTER_CODES(LC_BASE_HANDLER)
#undef LC_BASE_HANDLER
  base[static_cast<uint8_t>(Code::kSinCos)] = kHSinCosS;
  base[static_cast<uint8_t>(Code::kVar)] = kHVar;
  return base;
}
constexpr std::array<uint8_t, kCodeCount> kBaseHandler = baseHandlers();

/// The step's handler, given the slot whose value the register holds (kNone: none): the
/// variant that takes the first operand reading that slot from the register.
uint8_t handlerOf(const Step& st, std::size_t in_register) {
  const uint8_t base = kBaseHandler[static_cast<uint8_t>(st.op)];
  if (base >= kHOther) return base;
  const uint32_t operands[4] = {st.a, st.b, st.c, st.d};
  for (int k = 0; k < stepOperandCount(st.op); ++k) {
    if (operands[k] == in_register) return static_cast<uint8_t>(base + 1 + k);
  }
  return base;
}

}  // namespace

std::vector<ThreadedStep> threadProgram(const EvalProgram& program, uint32_t n_slots) {
  // Reordered only where every slot is written once (a slot written twice would make an order
  // of its readers and writers matter that the schedule does not track).
  const std::vector<Step> order =
      program.single_assignment ? chainOrder(program.code, n_slots) : program.code;
  std::vector<ThreadedStep> threaded;
  threaded.reserve(order.size() + 1);
  std::size_t in_register = kNone;  // the slot the register holds after the previous step
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Step& st = order[k];
    uint8_t h = handlerOf(st, in_register);
    in_register = h < kHSinCosS ? st.out : kNone;
    if (h == kHSinCosS) {
      // Leave in the register the result the next step reads (the sine if both).
      const bool next_reads_cos =
          k + 1 < order.size() && !readsSlot(order[k + 1], st.out) && readsSlot(order[k + 1], st.c);
      h = next_reads_cos ? kHSinCosC : kHSinCosS;
      in_register = next_reads_cos ? st.c : st.out;
    }
    threaded.push_back({h, st.op, st.out, st.a, st.b, st.c, st.d});
  }
  threaded.push_back({kHEnd, Code::kConst, 0, 0, 0, 0, 0});
  return threaded;
}

}  // namespace lc::runtime
