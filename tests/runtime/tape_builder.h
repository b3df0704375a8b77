#pragma once
// A tiny tape builder for runtime tests (runtime_tests links lc_runtime only, not lang's Dag):
// appends SSA instructions (out == index) and returns their slots.

#include <string>

#include "ir/tape.h"

namespace lc::runtime::testing {

class TapeBuilder {
 public:
  explicit TapeBuilder(uint32_t n_vars) {
    tape_.n_vars = n_vars;
    for (uint32_t i = 0; i < n_vars; ++i)
      tape_.var_names.push_back("q[" + std::to_string(i + 1) + "]");
  }
  uint32_t var(uint32_t i) { return push({Op::kVar, 0, i, 0, 0}); }
  uint32_t constant(double v) {
    tape_.constants.push_back(v);
    return push({Op::kConst, 0, static_cast<uint32_t>(tape_.constants.size() - 1), 0, 0});
  }
  uint32_t op(Op op, uint32_t a, uint32_t b = 0, uint32_t c = 0) { return push({op, 0, a, b, c}); }
  uint32_t powi(uint32_t a, int n) {
    return push({Op::kPowInt, 0, a, static_cast<uint32_t>(n), 0});
  }
  void output(uint32_t slot, std::string name) {
    tape_.outputs.push_back(slot);
    tape_.output_names.push_back(std::move(name));
  }
  /// Attaches an origin to the last instruction.
  void origin(std::string where, std::string what) {
    tape_.origins.push_back({std::move(where), std::move(what)});
    tape_.origin.back() = static_cast<uint32_t>(tape_.origins.size() - 1);
  }
  const Tape& tape() const { return tape_; }
  Tape take() { return std::move(tape_); }

 private:
  uint32_t push(Instr ins) {
    ins.out = static_cast<uint32_t>(tape_.code.size());
    tape_.code.push_back(ins);
    tape_.origin.push_back(kNoOrigin);
    tape_.n_slots = static_cast<uint32_t>(tape_.code.size());
    return ins.out;
  }
  Tape tape_;
};

}  // namespace lc::runtime::testing
