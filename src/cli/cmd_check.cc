// lcrun check SPEC [--set k=v]... [--dump-tape]: compile a spec and report its mistakes, or a
// short summary of what it compiles to.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "src/cli/cli_values.h"
#include "src/cli/commands.h"
#include "src/pipeline/compile_spec.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/terminal.h"

namespace lc::cli {
namespace {

int countLiterals(const runtime::Formula& f) {
  int n = 0;
  for (const runtime::Formula::Node& node : f.nodes)
    n += node.kind == runtime::Formula::Kind::kLiteral && !node.alternative;
  return n;
}

/// "3 comparisons", or what a task folded to a constant means ("1 >= 2" is no constraint).
std::string taskPhrase(const runtime::Formula& task) {
  const int literals = countLiterals(task);
  if (literals > 0) {
    return std::to_string(literals) + (literals == 1 ? " comparison" : " comparisons");
  }
  const bool never =
      !task.nodes.empty() && task.nodes[task.root].kind == runtime::Formula::Kind::kFalse;
  return never ? "always false (its constraints are constant; no configuration satisfies it)"
               : "always true (no constraint on q)";
}

std::string summary(const runtime::CompiledSpec& spec) {
  std::ostringstream out;
  out << spec.source_path << ": ok\n";
  out << "  robot    " << (spec.robot_name.empty() ? "(none)" : spec.robot_name) << "\n";
  out << "  joints   " << spec.joints.size() << ":";
  for (const runtime::JointSpec& j : spec.joints) out << " " << j.name;
  out << "\n";
  out << "  task     " << taskPhrase(spec.task) << " ("
      << (!spec.joint_limits ? "joint_limits = false: the lattice spans one turn of every joint"
          : spec.robot_name.empty() ? "no robot: the lattice spans one turn of every joint"
                                    : "joint limits from the robot model are kept by the lattice")
      << "), horizon T = " << spec.horizon << "\n";
  int frozen = 0, fixed = 0;
  for (const runtime::FaultSpec& f : spec.faults) {
    (f.kind == runtime::FaultSpec::Kind::kFrozen ? frozen : fixed) += 1;
  }
  out << "  faults   " << spec.faults.size() << " (" << frozen << " frozen-joint, " << fixed
      << " static)";
  for (std::size_t i = 0; i < spec.faults.size() && i < 8; ++i) out << " " << spec.faults[i].name;
  if (spec.faults.size() > 8) out << " ...";
  out << "\n";
  out << "  grid     " << spec.grid.ndText() << ", "
      << (spec.grid.containment == runtime::ContainmentMode::kFast ? "fast" : "certified")
      << " containment, split depth " << spec.grid.split_depth << "\n";
  const runtime::TimeSpec& time = spec.time;
  if (time.extended) {
    out << "  time     time-extended (docs/semantics.md section 9), n_t = " << time.n_t
        << " slices of tau = " << spec.horizon / time.n_t << ": " << time.reason
        << (time.reason_where.empty() || time.reason_where == "--set"
                ? ""
                : " (" + time.reason_where + ")")
        << "\n";
  } else {
    out << "  time     time-free (t only in progress constraints: the reduction of "
           "docs/semantics.md section 2)\n";
  }
  const char* default_perf = time.extended ? "L_w (the time-extended default)" : "eq. 15 (default)";
  out << "  perf     " << (spec.perf.is_default ? default_perf : "custom, " + spec.perf.where)
      << "\n";
  for (const runtime::PathSpec& p : spec.paths) out << "  path     " << p.name << "\n";
  if (spec.baseline.joint_interpolated) out << "  baseline joint_interpolated\n";
  for (const runtime::ParamValue& p : spec.params) {
    if (!p.computed.empty()) {
      const double gap = std::abs(p.bound - p.value[0]) / std::max(1.0, std::abs(p.value[0]));
      char rel[64];
      std::snprintf(rel, sizeof rel, "%.2g%%", 100 * gap);
      out << "  computed " << p.name << " = " << p.computed << "(...) = " << p.value[0] << " ("
          << (p.computed == "max_over_q" ? "certified: true maximum <= "
                                         : "certified: true minimum >= ")
          << p.bound << ", within " << rel << "; attained at q =";
      for (double x : p.at_deg) out << " " << x;
      out << " deg)\n";
    }
    if (!p.overridden) continue;
    out << "  --set    " << p.name << " =";
    for (double v : p.value) out << " " << v;
    out << "\n";
  }
  out << "  tape     " << spec.tape.code.size() << " instructions, " << spec.tape.constants.size()
      << " constants, " << spec.tape.outputs.size() << " outputs\n";
  return out.str();
}

}  // namespace

int runCheck(const CheckArgs& args) {
  const lang::CompileResult result =
      compileAndReport(args.spec, args.sets, nullptr, 0, args.robot_root);
  if (!result.ok()) return kExitSpecError;
  std::cout << summary(result.spec);
  if (args.dump_tape) {
    std::cout << "\n# tape\n" << result.spec.tape.dump();
    std::cout << "\n# perf tape (variables Lw, util_lo, util_hi)\n" << result.spec.perf.tape.dump();
  }
  return kExitOk;
}

}  // namespace lc::cli
