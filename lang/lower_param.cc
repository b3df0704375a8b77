// Params: constant values, computed once per compile, replaced by `--set NAME=VALUE`.

#include <numbers>

#include "lang/builtins.h"
#include "lang/lowerer.h"

namespace lc::lang {

Value Lowerer::paramValue(const Symbol& sym) {
  auto it = env_.params.find(sym.name);
  if (it == env_.params.end()) {
    if (env_.params_in_progress[sym.name]) return Value::error();  // cycle: reported already
    lowerDependencies(sym);
    env_.params_in_progress[sym.name] = true;
    std::optional<ConstValue> c = computeParam(sym);
    env_.params_in_progress[sym.name] = false;
    it = env_.params.emplace(sym.name, std::move(c)).first;
  }
  return it->second ? materialize(*it->second) : Value::error();
}

std::optional<ConstValue> Lowerer::computeParam(const Symbol& sym) {
  if (isExtremumCall(*sym.param->value)) {
    return computeExtremumParam(sym, env_.overrides.count(sym.name) > 0);
  }
  LowerContext ctx;
  ctx.allow_q = false;
  ctx.allow_t = false;
  ctx.construct = "a param";
  const Value v = lower(*sym.param->value, nullptr, ctx);
  std::optional<ConstValue> declared;
  if (v.ok() && !isConstantValue(dag_, v)) {
    error(sym.param->value->range, "the value of param '" + sym.name +
                                       "' must be a constant; it depends on the joints or "
                                       "time (use a let)");
  } else if (v.ok()) {
    declared = toConst(dag_, v);
  }
  if (env_.overrides.count(sym.name)) return overrideValue(sym, declared ? &*declared : nullptr);
  return declared;
}

// The front end does not solve: it compiles e to a tape over the task joints and records a
// request; lang/compiler.cc has the request answered (runtime/optim/extremum.h in lcrun) and
// compiles again with the answer. A --set of the param skips the computation.
std::optional<ConstValue> Lowerer::computeExtremumParam(const Symbol& sym, bool overridden) {
  const Expr& call = *sym.param->value;
  if (call.args.size() != 1) return std::nullopt;  // arity: reported by the resolver
  const bool maximise = findBuiltin(call.text)->id == BuiltinId::kMaxOverQ;
  const std::string what = call.text + "(...)";
  LowerContext ctx;
  ctx.allow_t = false;
  ctx.construct = maximise ? "max_over_q(...)" : "min_over_q(...)";
  // Lowered into this Dag when it admits q (lets then lower once and report once), else in a
  // lowerer without the restriction (a param first used from a perf block).
  Lowerer unrestricted(env_, dag_);
  Lowerer& lowerer = base_.allow_q ? *this : unrestricted;
  const Value v = lowerer.lower(*call.args[0], nullptr, ctx);
  if (!v.ok()) return std::nullopt;  // reported, or waits for another computed param
  if (v.kind != Value::Kind::kScalar) {
    error(call.args[0]->range, what + " needs a scalar expression; got " + v.shapePhrase());
    return std::nullopt;
  }
  ConstValue value{Value::Kind::kScalar, 1, 1, {0.0}, {v.elems[0].dim}};
  if (overridden) return overrideValue(sym, &value);
  if (env_.joints.taskCount() == 0) return std::nullopt;  // no joints: reported by `joints`
  if (env_.computed) {
    const auto it = env_.computed->find(sym.name);
    if (it != env_.computed->end()) {
      value.values[0] = it->second.value;
      return value;
    }
  }
  ExtremumRequest request;
  request.param = sym.name;
  request.maximise = maximise;
  const std::vector<std::string> var_names = env_.joints.varNames();
  const NodeId out = v.elems[0].node;
  const std::string out_name = sym.name;
  request.tape =
      dag_.emit(std::span<const NodeId>(&out, 1), std::span<const std::string>(&out_name, 1),
                static_cast<uint32_t>(var_names.size()), var_names);
  request.where = env_.file->where(call.range.begin);
  request.text = std::string(env_.file->slice(call.range));
  request.range = call.range;
  env_.requests.push_back(std::move(request));
  return std::nullopt;
}

std::optional<ConstValue> Lowerer::overrideValue(const Symbol& sym, const ConstValue* declared) {
  const ParsedOverride& po = env_.overrides.at(sym.name);
  const SourceFile* file = env_.override_files.at(sym.name);
  DiagnosticEngine& diags = *env_.diags;
  ConstValue c{po.kind, po.rows, po.cols, {}, {}};
  if (declared &&
      (declared->kind != po.kind || declared->rows != po.rows || declared->cols != po.cols)) {
    const Value shape_of_declared{declared->kind, declared->rows, declared->cols, {}};
    const Value shape_of_given{po.kind, po.rows, po.cols, {}};
    diags.error(file, po.value_range,
                "'" + sym.name + "' is " + shape_of_declared.shapePhrase() + ", but --set gives " +
                    shape_of_given.shapePhrase());
    diags.note(env_.file, sym.range, "'" + sym.name + "' defined here");
    if (sym.name == "n_d" && declared->kind == Value::Kind::kScalar &&
        po.kind == Value::Kind::kVector) {
      // The usual `param n_d = 20  grid { n_d = n_d }`: say how to get one n_d per joint.
      diags.note(env_.file, sym.range,
                 "for one n_d per task joint declare it as a vector "
                 "(param n_d = [..], one per task joint)");
    }
    return std::nullopt;
  }
  for (std::size_t i = 0; i < po.numbers.size(); ++i) {
    const Dim declared_dim = declared ? declared->dims[i] : Dim::kFree;
    double v = po.numbers[i];
    Dim d = declared_dim;
    if (po.units[i] != Unit::kNone) {
      if (declared_dim == Dim::kLength) {
        diags.error(file, po.value_range,
                    "'" + sym.name +
                        "' is a length; it cannot be set "
                        "to an angle");
        diags.note(env_.file, sym.range, "'" + sym.name + "' defined here");
        return std::nullopt;
      }
      d = Dim::kAngle;
      if (po.units[i] == Unit::kDeg) v *= std::numbers::pi / 180.0;
    } else if (declared_dim == Dim::kAngle) {
      v *= std::numbers::pi / 180.0;  // a number without unit next to an angle is degrees
    }
    c.values.push_back(v);
    c.dims.push_back(d);
  }
  return c;
}

}  // namespace lc::lang
