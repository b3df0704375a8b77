// The flat tape: output lookup, dead-code elimination and the --dump-tape listing.

#include "ir/tape.h"

#include <bit>
#include <unordered_map>

#include "ir/check.h"
#include "ir/text.h"

namespace lc::runtime {

int Tape::outputIndex(const std::string& name) const {
  for (std::size_t i = 0; i < output_names.size(); ++i) {
    if (output_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

/// Slot operands of an instruction, in order (at most 3).
int slotOperands(const Instr& ins, uint32_t ops[3]) {
  const int n = operandCount(ins.op);
  if (n > 0) ops[0] = ins.a;
  if (n > 1) ops[1] = ins.b;
  if (n > 2) ops[2] = ins.c;
  return n;
}

uint32_t* slotOperandRef(Instr& ins, int k) { return k == 0 ? &ins.a : k == 1 ? &ins.b : &ins.c; }

}  // namespace

Tape Tape::extract(const std::vector<uint32_t>& output_indices) const {
  // Which instruction writes each slot (the emitter writes every slot once).
  std::vector<uint32_t> writer(n_slots, kNoOrigin);
  for (uint32_t i = 0; i < code.size(); ++i) {
    LC_CHECK(code[i].out < n_slots, "malformed tape: output slot out of range");
    writer[code[i].out] = i;
  }
  std::vector<char> live(code.size(), 0);
  for (uint32_t k : output_indices) {
    LC_CHECK(k < outputs.size(), "extract: output index out of range");
    const uint32_t w = writer[outputs[k]];
    LC_CHECK(w != kNoOrigin, "extract: output slot never written");
    live[w] = 1;
  }
  // Backwards sweep: operands are always written before their readers.
  for (uint32_t i = static_cast<uint32_t>(code.size()); i-- > 0;) {
    if (!live[i]) continue;
    uint32_t ops[3];
    const int n = slotOperands(code[i], ops);
    for (int k = 0; k < n; ++k) {
      const uint32_t w = writer[ops[k]];
      LC_CHECK(w != kNoOrigin && w < i, "extract: operand not written before use");
      live[w] = 1;
    }
  }
  Tape t;
  t.n_vars = n_vars;
  t.var_names = var_names;
  std::vector<uint32_t> new_slot(n_slots, kNoOrigin);
  std::unordered_map<uint32_t, uint32_t> new_origin;
  std::unordered_map<uint64_t, uint32_t> new_const;  // by bit pattern: constants pooled
  for (uint32_t i = 0; i < code.size(); ++i) {
    if (!live[i]) continue;
    Instr ins = code[i];
    uint32_t ops[3];
    const int n = slotOperands(ins, ops);
    for (int k = 0; k < n; ++k) *slotOperandRef(ins, k) = new_slot[ops[k]];
    if (ins.op == Op::kConst) {
      const double v = constants.at(ins.a);
      const auto bits = std::bit_cast<uint64_t>(v);
      auto [it, added] = new_const.try_emplace(bits, static_cast<uint32_t>(t.constants.size()));
      if (added) t.constants.push_back(v);
      ins.a = it->second;
    }
    ins.out = static_cast<uint32_t>(t.code.size());
    new_slot[code[i].out] = ins.out;
    uint32_t o = i < origin.size() ? origin[i] : kNoOrigin;
    if (o != kNoOrigin) {
      auto [it, added] = new_origin.try_emplace(o, static_cast<uint32_t>(t.origins.size()));
      if (added) t.origins.push_back(origins.at(o));
      o = it->second;
    }
    t.code.push_back(ins);
    t.origin.push_back(o);
  }
  t.n_slots = static_cast<uint32_t>(t.code.size());
  for (uint32_t k : output_indices) {
    t.outputs.push_back(new_slot[outputs[k]]);
    t.output_names.push_back(k < output_names.size() ? output_names[k] : std::string());
  }
  return t;
}

std::string Tape::dump() const {
  // Which slots hold constants, so operands can show the value inline.
  std::vector<int64_t> const_of(n_slots, -1);
  for (const Instr& ins : code) {
    if (ins.op == Op::kConst && ins.out < n_slots) const_of[ins.out] = ins.a;
  }
  auto operand = [&](uint32_t slot) {
    if (slot < n_slots && const_of[slot] >= 0) return shortestText(constants.at(const_of[slot]));
    return "%" + std::to_string(slot);
  };
  std::string s = "tape: " + std::to_string(n_vars) + " vars, " + std::to_string(code.size()) +
                  " instructions, " + std::to_string(constants.size()) + " constants, " +
                  std::to_string(outputs.size()) + " outputs\n";
  for (std::size_t i = 0; i < code.size(); ++i) {
    const Instr& ins = code[i];
    std::string line = "  %" + std::to_string(ins.out) + " = " + opName(ins.op);
    if (ins.op == Op::kConst) {
      line += " " + shortestText(constants.at(ins.a));
    } else if (ins.op == Op::kVar) {
      line +=
          " " + (ins.a < var_names.size() ? var_names[ins.a] : "x[" + std::to_string(ins.a) + "]");
    } else {
      uint32_t ops[3];
      const int n = slotOperands(ins, ops);
      for (int k = 0; k < n; ++k) line += (k == 0 ? " " : ", ") + operand(ops[k]);
      if (opInfo(ins.op).immediate_b) line += ", " + std::to_string(static_cast<int32_t>(ins.b));
    }
    const uint32_t o = i < origin.size() ? origin[i] : kNoOrigin;
    if (o != kNoOrigin && o < origins.size()) {
      if (line.size() < 32) line.resize(32, ' ');
      line += "  ; " + origins[o].where;
      if (!origins[o].what.empty()) line += "  " + origins[o].what;
    }
    s += line + "\n";
  }
  s += "outputs:\n";
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const std::string name = k < output_names.size() ? output_names[k] : "#" + std::to_string(k);
    s += "  " + name + " = " + operand(outputs[k]) + "\n";
  }
  return s;
}

}  // namespace lc::runtime
