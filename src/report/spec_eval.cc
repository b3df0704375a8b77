#include "src/report/spec_eval.h"

#include <cmath>

#include "ir/units.h"
#include "lang/value_ops.h"
#include "runtime/eval/tape_eval.h"

namespace lc::cli {
namespace {

using nlohmann::ordered_json;

/// JSON has no infinities: -inf utility (a constraint without t fails) is written as null.
ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(); }

/// The message naming the source of the instruction that went non-finite.
std::string nonFiniteMessage(const runtime::Tape& tape, uint32_t instr, const std::string& point) {
  std::string where = "an expression without source location";
  if (instr < tape.origin.size() && tape.origin[instr] != runtime::kNoOrigin) {
    const runtime::Origin& o = tape.origins[tape.origin[instr]];
    where = o.where + ": '" + o.what + "'";
  }
  return "evaluation at " + point + " gives a value that is not a finite number at " + where;
}

void addLiterals(const runtime::Formula& f, const runtime::Tape& tape,
                 const std::vector<double>& out, ordered_json* list) {
  for (const runtime::Formula::Node& n : f.nodes) {
    if (n.kind != runtime::Formula::Kind::kLiteral || n.alternative) continue;
    // The margin in the literal's own unit, as the spec writes it: an angle in degrees.
    const double h = out[n.output];
    const bool angle = n.unit == runtime::Formula::Unit::kAngle;
    const char* unit = angle ? "deg" : n.unit == runtime::Formula::Unit::kLength ? "mm" : "";
    list->push_back(ordered_json{{"name", tape.output_names[n.output]},
                                 {"where", n.where},
                                 {"text", n.text},
                                 {"h", number(angle ? degrees(h) : h)},
                                 {"unit", unit},
                                 {"holds", h <= 0}});
  }
}

}  // namespace

std::string jointCountError(const runtime::CompiledSpec& spec, std::size_t values) {
  if (values == spec.joints.size()) return "";
  std::string names;
  for (const runtime::JointSpec& jt : spec.joints) names += (names.empty() ? "" : ", ") + jt.name;
  return std::to_string(values) + " value" + (values == 1 ? "" : "s") + ", but the spec has " +
         std::to_string(spec.joints.size()) + " task joints (" + names + ")";
}

std::string timeError(const runtime::CompiledSpec& spec, std::optional<double> t) {
  if (!spec.time.extended) {
    if (!t) return "";
    return "the spec is time-free: t appears only in progress literals, which are reduced to "
           "its utility (docs/semantics.md 2); a time applies to time-extended specs only";
  }
  if (t && !(*t >= 0 && *t <= spec.horizon)) {
    return "t = " + lang::formatNumber(*t) +
           " is outside [0, T = " + lang::formatNumber(spec.horizon) + "]";
  }
  return "";
}

bool evalSpecAt(const runtime::CompiledSpec& spec, const std::vector<double>& q_deg,
                std::optional<double> t, ordered_json* result, std::string* error) {
  const runtime::Tape& tape = spec.tape;
  std::vector<double> q;
  std::string q_text;
  for (double d : q_deg) {
    q.push_back(d * kDegToRad);
    q_text += (q_text.empty() ? "" : ", ") + lang::formatNumber(d);
  }
  q_text = "q = (" + q_text + ") deg";
  std::vector<double> vars = q;  // time-extended: t is the tape's last variable
  if (spec.time.extended) {
    vars.push_back(t.value_or(0.0));
    q_text += ", t = " + lang::formatNumber(vars.back());
  }
  std::vector<double> out(tape.outputs.size());
  runtime::ValueEvaluator values(tape);
  const runtime::EvalStatus status = values.eval(vars, out);
  if (!status.ok) {
    *error = nonFiniteMessage(tape, status.bad_instr, q_text);
    return false;
  }
  const double util = out[spec.util_output];
  std::vector<double> grad(vars.size());
  ordered_json grad_json;
  if (std::isfinite(util)) {
    runtime::GradientEvaluator gradient(tape);
    double value = 0;
    const runtime::EvalStatus gs = gradient.eval(vars, spec.util_output, &value, grad);
    if (!gs.ok) {
      *error = nonFiniteMessage(tape, gs.bad_instr, q_text) + " (in the gradient of util)";
      return false;
    }
    for (std::size_t k = 0; k < q.size(); ++k) grad_json.push_back(grad[k] * kDegToRad);  // /deg
  }
  bool in_limits = true;
  for (std::size_t j = 0; j < q.size(); ++j) {
    in_limits = in_limits && spec.joints[j].lo <= q[j] && q[j] <= spec.joints[j].hi;
  }
  ordered_json& j = *result;
  j = ordered_json::object();
  j["spec"] = spec.name;
  j["q_deg"] = q_deg;
  if (spec.time.extended) {
    j["t"] = vars.back();
    j["t_from"] = t ? "given" : "default (t = 0)";
  }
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
    if (f.kind == runtime::FaultSpec::Kind::kStatic)
      addLiterals(f.constraint, tape, out, &literals);
  }
  j["literals"] = literals;
  return true;
}

}  // namespace lc::cli
