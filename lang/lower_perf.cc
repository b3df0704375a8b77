// The `perf` item: the performance measure's own tape over Lw, util_lo, util_hi (and t_lo,
// t_hi when time-extended), or the default of eq. 15.

#include <span>

#include "lang/spec_builder.h"

namespace lc::lang {

void SpecBuilder::lowerPerf() {
  // Default (eq. 15): perf = Lw if Lw < 1 (decided with goal_tol), else 1 + util_lo.
  // Time-extended (docs/semantics.md 9): perf = Lw; the tape has two more variables, t_lo, t_hi.
  const bool timed = spec_.time.extended;
  Dag dag;
  const NodeId lw = dag.variable(0), util_lo = dag.variable(1), util_hi = dag.variable(2);
  NodeId perf =
      timed ? lw
            : dag.select(dag.binary(runtime::Op::kSub, dag.constant(1 - spec_.goal_tol), lw),
                         dag.binary(runtime::Op::kAdd, dag.constant(1), util_lo), lw);
  spec_.perf.is_default = true;
  const auto items = itemsOf<PerfItem>("perf", true);
  if (!items.empty()) {
    Lowerer lowerer(env_, dag, LowerContext{false, false, false, "perf"});
    Bindings vars;
    vars.values = {{"Lw", Value::scalar({lw, Dim::kScalar})},
                   {"util", Value::scalar({util_lo, Dim::kScalar})},
                   {"util_lo", Value::scalar({util_lo, Dim::kScalar})},
                   {"util_hi", Value::scalar({util_hi, Dim::kScalar})}};
    vars.values.push_back({"t_lo", Value::scalar({dag.variable(3), Dim::kScalar})});
    vars.values.push_back({"t_hi", Value::scalar({dag.variable(4), Dim::kScalar})});
    const Expr& e = *items[0]->value;
    const Value v = lowerer.lower(e, &vars, LowerContext{false, false, false, "perf"});
    if (!v.ok()) return;
    if (!v.isScalar()) {
      error(e.range, "perf must be a scalar, got " + v.shapePhrase());
      return;
    }
    perf = v.elem().node;
    if (!timed && (dag.dependsOn(perf, 3) || dag.dependsOn(perf, 4))) {
      error(e.range,
            "perf uses t_lo or t_hi, the time interval of a space-time cell, but this "
            "spec is time-free (set n_t to run it time-extended, docs/semantics.md section 9)");
      return;
    }
    spec_.perf.is_default = false;
    spec_.perf.where = file_.where(e.range.begin);
  }
  const std::vector<std::string> out_names = {"perf"};
  std::vector<std::string> var_names = {"Lw", "util_lo", "util_hi"};
  if (timed) var_names.insert(var_names.end(), {"t_lo", "t_hi"});
  spec_.perf.tape = dag.emit(std::span<const NodeId>(&perf, 1), out_names,
                             static_cast<uint32_t>(var_names.size()), var_names);
}

}  // namespace lc::lang
