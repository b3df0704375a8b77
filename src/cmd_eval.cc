// lcrun eval SPEC --at A,B,... [--set k=v]...: evaluate a compiled spec at one configuration
// (degrees, one value per task joint) and print one JSON object.

#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "lang/value_ops.h"
#include "runtime/eval/tape_eval.h"
#include "src/cli_values.h"
#include "src/compile_spec.h"
#include "src/exit_codes.h"
#include "src/terminal.h"
#include "src/commands.h"

namespace lc::cli {
namespace {

using nlohmann::ordered_json;

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// JSON has no infinities: -inf utility (a constraint without t fails) is written as null.
ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(); }

/// "lcrun: error: ..." naming the source of the instruction that went non-finite.
std::string nonFiniteMessage(const runtime::Tape& tape, uint32_t instr, const std::string& q) {
  std::string where = "an expression without source location";
  if (instr < tape.origin.size() && tape.origin[instr] != runtime::kNoOrigin) {
    const runtime::Origin& o = tape.origins[tape.origin[instr]];
    where = o.where + ": '" + o.what + "'";
  }
  return "evaluation at q = (" + q + ") deg gives a value that is not a finite number at " +
         where;
}

void addLiterals(const runtime::Formula& f, const runtime::Tape& tape,
                 const std::vector<double>& out, ordered_json* list) {
  for (const runtime::Formula::Node& n : f.nodes) {
    if (n.kind != runtime::Formula::Kind::kLiteral) continue;
    const double h = out[n.output];
    list->push_back(ordered_json{{"name", tape.output_names[n.output]},
                                 {"where", n.where},
                                 {"text", n.text},
                                 {"h", number(h)},
                                 {"holds", h <= 0}});
  }
}

int evaluate(const runtime::CompiledSpec& spec, const std::vector<double>& q_deg) {
  const runtime::Tape& tape = spec.tape;
  std::vector<double> q;
  std::string q_text;
  for (double d : q_deg) {
    q.push_back(d * kDegToRad);
    q_text += (q_text.empty() ? "" : ", ") + lang::formatNumber(d);
  }
  std::vector<double> out(tape.outputs.size());
  runtime::ValueEvaluator values(tape);
  const runtime::EvalStatus status = values.eval(q, out);
  if (!status.ok) {
    printError(nonFiniteMessage(tape, status.bad_instr, q_text));
    return kExitSpecError;
  }
  const double util = out[spec.util_output];
  std::vector<double> grad(q.size());
  ordered_json grad_json;
  if (std::isfinite(util)) {
    runtime::GradientEvaluator gradient(tape);
    double value = 0;
    const runtime::EvalStatus gs = gradient.eval(q, spec.util_output, &value, grad);
    if (!gs.ok) {
      printError(nonFiniteMessage(tape, gs.bad_instr, q_text) + " (in the gradient of util)");
      return kExitSpecError;
    }
    for (double g : grad) grad_json.push_back(g * kDegToRad);  // per degree
  }
  bool in_limits = true;
  for (std::size_t j = 0; j < q.size(); ++j) {
    in_limits = in_limits && spec.joints[j].lo <= q[j] && q[j] <= spec.joints[j].hi;
  }
  ordered_json j;
  j["spec"] = spec.name;
  j["q_deg"] = q_deg;
  if (spec.position_output) {
    const uint32_t p = *spec.position_output;
    j["position"] = {out[p], out[p + 1], out[p + 2]};
  }
  j["util"] = number(util);
  j["phi"] = number(out[spec.phi_output]);
  j["in_limits"] = in_limits;
  j["in_fct"] = in_limits && out[spec.phi_output] <= 0;
  j["grad_util"] = grad_json;
  ordered_json literals = ordered_json::array();
  addLiterals(spec.task, tape, out, &literals);
  for (const runtime::FaultSpec& f : spec.faults) {
    if (f.kind == runtime::FaultSpec::Kind::kStatic) addLiterals(f.constraint, tape, out, &literals);
  }
  j["literals"] = literals;
  std::cout << j.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

int runEval(const EvalArgs& args) {
  std::vector<double> q_deg;
  std::string error;
  if (!parseNumberList(args.at, &q_deg, &error)) {
    printError("--at: " + error);
    return kExitUsageError;
  }
  const lang::CompileResult result = compileAndReport(args.spec, args.sets);
  if (!result.ok()) return kExitSpecError;
  const runtime::CompiledSpec& spec = result.spec;
  if (q_deg.size() != spec.joints.size()) {
    std::string names;
    for (const runtime::JointSpec& jt : spec.joints) names += (names.empty() ? "" : ", ") + jt.name;
    printError("--at gives " + std::to_string(q_deg.size()) + " value" +
               (q_deg.size() == 1 ? "" : "s") + ", but the spec has " +
               std::to_string(spec.joints.size()) + " task joints (" + names + ")");
    return kExitUsageError;
  }
  return evaluate(spec, q_deg);
}

}  // namespace lc::cli
