#include "src/report/nothing_inside.h"

#include <fmt/core.h>

#include <algorithm>

#include "ir/op_table.h"

namespace lc::cli {

namespace {

/// Bit j set when tape output `output` depends on variable j (j < 64).
uint64_t outputVariables(const runtime::Tape& tape, uint32_t output) {
  std::vector<uint64_t> slot(tape.n_slots, 0);
  for (const runtime::Instr& in : tape.code) {
    uint64_t d = 0;
    if (in.op == runtime::Op::kVar) {
      d = in.a < 64 ? uint64_t{1} << in.a : 0;
    } else if (in.op != runtime::Op::kConst) {
      const uint32_t operands[3] = {in.a, in.b, in.c};
      for (int k = 0; k < runtime::operandCount(in.op); ++k) d |= slot[operands[k]];
    }
    slot[in.out] = d;
  }
  return output < tape.outputs.size() ? slot[tape.outputs[output]] : 0;
}

std::string joinWords(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) s += (i ? ", " : "") + words[i];
  return s;
}

/// The cell width of joint j, degrees.
double widthDeg(const runtime::CompiledSpec& spec, std::size_t j) {
  const runtime::GridSpec& g = spec.grid;
  const int n_d = g.byJoint() && j < g.n_d_joints.size() ? g.n_d_joints[j] : g.n_d;
  return 360.0 / std::max(n_d, 1);
}

}  // namespace

std::vector<DecidingLiteral> decidingLiterals(const runtime::CompiledSpec& spec,
                                              const runtime::DecomposeStats& stats) {
  std::vector<DecidingLiteral> out;
  for (std::size_t n = 0; n < stats.deciding_cells.size() && n < spec.task.nodes.size(); ++n) {
    if (stats.deciding_cells[n] == 0) continue;
    const runtime::Formula::Node& node = spec.task.nodes[n];
    DecidingLiteral d{static_cast<uint32_t>(n), node.text, node.where, stats.deciding_cells[n], {}};
    const uint64_t vars = outputVariables(spec.tape, node.output);
    for (std::size_t j = 0; j < spec.joints.size() && j < 64; ++j) {
      if (vars >> j & 1) d.joints.push_back(spec.joints[j].name);
    }
    out.push_back(std::move(d));
  }
  std::stable_sort(out.begin(), out.end(), [](const DecidingLiteral& a, const DecidingLiteral& b) {
    return a.cells > b.cells;
  });
  return out;
}

std::vector<std::string> nothingInsideHints(const runtime::CompiledSpec& spec,
                                            const runtime::DecomposeOptions& options,
                                            const runtime::DecomposeStats& stats,
                                            const std::vector<DecidingLiteral>& literals) {
  std::vector<std::string> hints;
  const DecidingLiteral* top = literals.empty() ? nullptr : &literals.front();
  if (stats.mixed > 0 && top && !top->joints.empty()) {
    std::vector<std::string> widths;
    for (std::size_t j = 0; j < spec.joints.size(); ++j) {
      if (std::count(top->joints.begin(), top->joints.end(), spec.joints[j].name)) {
        widths.push_back(fmt::format("{} {:g} deg", spec.joints[j].name, widthDeg(spec, j)));
      }
    }
    hints.push_back(fmt::format(
        "a finer n_d on the joints '{}' depends on ({}; cells now {} wide): {} mixed cells hold "
        "points where the task holds, and smaller cells there can be inside",
        top->text, joinWords(top->joints), joinWords(widths), stats.mixed));
  }
  if (top) {
    hints.push_back(fmt::format(
        "a wider tolerance in '{}' ({}), the literal that decided the most cells ({}), lets more "
        "configurations satisfy the task",
        top->text, top->where, top->cells));
  }
  if (stats.unknown > 0 && options.containment.mode == runtime::ContainmentMode::kCertified) {
    hints.push_back(
        fmt::format("--split-depth {} (now {}) may decide some of the {} unknown cells",
                    std::min(options.containment.split_depth + 4, runtime::kMaxSplitDepth),
                    options.containment.split_depth, stats.unknown));
  }
  if (stats.inside > 0 && !spec.paths.empty()) {
    hints.push_back(
        "inside cells exist away from the start: move the start, or raise the path's snap_max");
  }
  return hints;
}

nlohmann::json nothingInsideJson(const runtime::CompiledSpec& spec,
                                 const runtime::DecomposeOptions& options,
                                 const runtime::DecomposeStats& stats, const std::string& reason) {
  const std::vector<DecidingLiteral> literals = decidingLiterals(spec, stats);
  nlohmann::json list = nlohmann::json::array();
  for (const DecidingLiteral& d : literals) {
    list.push_back(
        {{"literal", d.text}, {"where", d.where}, {"cells", d.cells}, {"joints", d.joints}});
  }
  return {{"reason", reason},
          {"deciding_literals", list},
          {"hints", nothingInsideHints(spec, options, stats, literals)}};
}

std::string nothingInsideText(const runtime::CompiledSpec& spec,
                              const runtime::DecomposeOptions& options,
                              const runtime::DecomposeStats& stats) {
  const std::vector<DecidingLiteral> literals = decidingLiterals(spec, stats);
  std::string s = fmt::format("deciding literal of the {} cells not inside (the largest margin):\n",
                              stats.in_limits - stats.inside);
  for (const DecidingLiteral& d : literals) {
    s += fmt::format("  {} cells: '{}' ({}; joints {})\n", d.cells, d.text, d.where,
                     joinWords(d.joints));
  }
  for (const std::string& h : nothingInsideHints(spec, options, stats, literals)) {
    s += "hint: " + h + "\n";
  }
  return s;
}

}  // namespace lc::cli
