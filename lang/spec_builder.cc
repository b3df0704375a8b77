#include "lang/spec_builder.h"

#include <cmath>
#include <cstring>
#include <numbers>

#include "lang/param_override.h"
#include "lang/time_reduction.h"

namespace lc::lang {

SpecBuilder::SpecBuilder(CompileResult& result, const SourceFile& file, const SpecAst& ast,
                         const CompileOptions& options, std::string spec_dir)
    : result_(result),
      spec_(result.spec),
      diags_(result.diags),
      file_(file),
      ast_(ast),
      options_(options),
      spec_dir_(std::move(spec_dir)) {}

SpecBuilder::~SpecBuilder() = default;

void SpecBuilder::error(SourceRange r, std::string message) {
  diags_.error(&file_, r, std::move(message));
}
void SpecBuilder::note(SourceRange r, std::string message) {
  diags_.note(&file_, r, std::move(message));
}

void SpecBuilder::settingError(const Setting& s, std::string message) {
  error(s.value->range, std::move(message));
  if (s.value->kind != ExprKind::kName) return;
  const auto it = env_.overrides.find(s.value->text);
  if (it == env_.overrides.end()) return;
  diags_.note(env_.override_files.at(it->first), it->second.value_range,
              "'" + it->first + "' is set here");
}

void SpecBuilder::run() {
  symbols_.build(ast_, diags_);
  parseOverrides();
  lowerRobot();
  lowerJoints();
  env_.file = &file_;
  env_.diags = &diags_;
  env_.symbols = &symbols_;
  env_.computed = &result_.computed;
  if (options_.guard) env_.guard = &options_.guard;
  lowerer_ = std::make_unique<Lowerer>(env_, dag_);
  checkOverrideNames();
  lowerSettings();
  lowerGlobals();
  lowerTask();
  lowerFaults();
  lowerGrid();
  decideTimeMode();
  if (horizon_s_setting_ != nullptr && !spec_.time.extended) {
    diags_.warning(&file_, horizon_s_setting_->key.range,
                   "'horizon_s' is not used: this spec is time-free, and its trajectory is timed "
                   "by the path's max_speed (docs/trajectories.md)");
  }
  finishTask();
  lowerPerf();
  lowerPaths();
  lowerBaseline();
  lowerOutput();
  lowerReport();
  // Extremum params still to compute: the box is the task joints' limits (before any range).
  for (ExtremumRequest& r : env_.requests) {
    for (std::size_t k = 0; k < spec_.joints.size(); ++k) {
      const bool known = k < model_limits_.size();
      r.lo.push_back(known ? model_limits_[k].first : spec_.joints[k].lo);
      r.hi.push_back(known ? model_limits_[k].second : spec_.joints[k].hi);
    }
    result_.pending.push_back(std::move(r));
  }
  if (!diags_.hasErrors() && result_.pending.empty()) emitTape();
  computeHash();
}

void SpecBuilder::parseOverrides() {
  for (const ParamOverride& o : options_.overrides) {
    result_.files.push_back(std::make_unique<SourceFile>("--set", o.text));
    const SourceFile* f = result_.files.back().get();
    ParsedOverride po;
    if (!parseOverride(*f, diags_, &po)) continue;
    if (env_.overrides.count(po.name)) {
      diags_.error(f, po.name_range, "'" + po.name + "' is set twice on the command line");
      diags_.note(env_.override_files.at(po.name), env_.overrides.at(po.name).name_range,
                  "first set here");
      continue;
    }
    env_.override_files[po.name] = f;
    env_.overrides[po.name] = std::move(po);
  }
}

void SpecBuilder::checkOverrideNames() {
  for (const auto& [name, po] : env_.overrides) {
    const SourceFile* f = env_.override_files.at(name);
    const Symbol* sym = symbols_.find(name);
    if (sym && sym->kind == SymbolKind::kParam) continue;
    if (name == "n_t" && !sym) {
      // The time slices (docs/semantics.md 9), settable on any spec: a time-free one then runs
      // time-extended.
      if (po.kind != Value::Kind::kScalar || po.units[0] != Unit::kNone ||
          po.numbers[0] != std::floor(po.numbers[0]) || po.numbers[0] < 1 ||
          po.numbers[0] > 10000) {
        diags_.error(f, po.value_range,
                     "n_t must be an integer from 1 to 10000 (time slices of [0, T])");
        continue;
      }
      set_n_t_ = static_cast<int>(po.numbers[0]);
      continue;
    }
    if (name == "n_d" && !sym) {
      // The lattice (docs/semantics.md 3), settable on a spec without a param n_d: one number
      // for every joint (--set n_d=14) or one per task joint (--set 'n_d=[20,20,12]').
      setNdOverride(po, f);
      continue;
    }
    if (sym) {
      diags_.error(f, po.name_range,
                   "'" + name + "' is a " + (sym->kind == SymbolKind::kLet ? "let" : "def") +
                       ", not a param; only params can be set with --set");
      diags_.note(&file_, sym->range, "'" + name + "' defined here");
      continue;
    }
    std::vector<std::string> params;
    for (const auto& [n, s] : symbols_.all()) {
      if (s.kind == SymbolKind::kParam) params.push_back(n);
    }
    const std::string guess = closestName(name, params);
    diags_.error(f, po.name_range,
                 "unknown param '" + name + "'" +
                     (guess.empty() ? std::string(" (the spec declares no such param)")
                                    : "; did you mean '" + guess + "'?"));
    if (!guess.empty())
      diags_.note(&file_, symbols_.find(guess)->range, "'" + guess + "' defined here");
  }
}

void SpecBuilder::setNdOverride(const ParsedOverride& po, const SourceFile* f) {
  if (po.kind == Value::Kind::kMatrix) {
    diags_.error(f, po.value_range,
                 "n_d must be an integer or a vector of integers (one per "
                 "task joint, e.g. [20,20,12]), got a matrix");
    return;
  }
  const bool list = po.kind == Value::Kind::kVector;
  if (list) {
    if (const std::string e = ndCountError(po.numbers.size()); !e.empty()) {
      diags_.error(f, po.value_range, e);
      return;
    }
  }
  std::vector<int> n_d;
  for (std::size_t j = 0; j < po.numbers.size(); ++j) {
    std::string e = po.units[j] != Unit::kNone
                        ? "n_d is a plain number (cells per 360 deg), not an angle"
                        : ndValueError(po.numbers[j], list ? static_cast<int>(j) : -1);
    if (!e.empty()) {
      diags_.error(f, po.value_range, e);
      return;
    }
    n_d.push_back(static_cast<int>(po.numbers[j]));
  }
  set_n_d_ = std::move(n_d);
  set_n_d_list_ = list;
}

// Every param and let is lowered once even if unused, so its mistakes are reported.
void SpecBuilder::lowerGlobals() {
  for (const Item& item : ast_.items) {
    if (const auto* p = std::get_if<ParamItem>(&item.node)) {
      const Symbol* sym = symbols_.find(p->name.text);
      if (!sym || sym->param != p || symbols_.isCyclic(sym->name)) continue;
      const Value v = lowerer_->paramValue(*sym);
      if (!v.ok()) continue;
      runtime::ParamValue pv;
      pv.name = p->name.text;
      pv.overridden = env_.overrides.count(p->name.text) > 0;
      for (const Elem& e : v.elems) {
        double x = 0;
        dag_.isConstant(e.node, &x);
        pv.value.push_back(e.dim == Dim::kAngle ? x * 180.0 / std::numbers::pi : x);
      }
      const auto computed = result_.computed.find(p->name.text);
      if (!pv.overridden && computed != result_.computed.end() && v.elems.size() == 1) {
        const ExtremumAnswer& a = computed->second;
        const double unit = v.elems[0].dim == Dim::kAngle ? 180.0 / std::numbers::pi : 1.0;
        pv.computed = p->value->text;
        pv.bound = a.bound * unit;
        pv.certified = a.certified;
        for (double x : a.at) pv.at_deg.push_back(x * 180.0 / std::numbers::pi);
      }
      spec_.params.push_back(std::move(pv));
    } else if (const auto* l = std::get_if<LetItem>(&item.node)) {
      const Symbol* sym = symbols_.find(l->name.text);
      if (sym && sym->let == l && !symbols_.isCyclic(sym->name)) {
        lowerer_->letValue(*sym);
      }
    }
  }
}

uint32_t SpecBuilder::addOutput(NodeId n, std::string name) {
  outputs_.push_back(n);
  output_names_.push_back(std::move(name));
  return static_cast<uint32_t>(outputs_.size() - 1);
}

runtime::Formula SpecBuilder::buildFormula(const CondTree& tree, uint32_t root,
                                           const std::string& prefix) {
  runtime::Formula f;
  int literal_count = 0;
  // Post-order copy: children get their indices first.
  auto copy = [&](auto&& self, uint32_t i) -> uint32_t {
    const CondTree::Node& n = tree.nodes[i];
    runtime::Formula::Node out;
    out.where = file_.where(n.range.begin);
    out.text = std::string(file_.slice(n.range));
    switch (n.kind) {
      case CondTree::Kind::kLiteral: {
        out.kind = runtime::Formula::Kind::kLiteral;
        // An alternative form follows its constraint and takes its number, marked.
        const std::string number = std::to_string(n.alternative ? literal_count : ++literal_count);
        out.output = addOutput(n.h, prefix + "[" + number + "]" + (n.alternative ? ".alt" : ""));
        out.alternative = n.alternative;
        out.unit = n.dim == Dim::kAngle    ? runtime::Formula::Unit::kAngle
                   : n.dim == Dim::kLength ? runtime::Formula::Unit::kLength
                                           : runtime::Formula::Unit::kNumber;
        const uint32_t t_var = env_.joints.timeVar();
        if (dag_.dependsOn(n.h, t_var)) {
          const auto lin = linearInTime(dag_, n.h, t_var);
          const bool progress = lin && lin->slope > 0;
          out.time =
              progress ? runtime::Formula::TimeUse::kProgress : runtime::Formula::TimeUse::kVarying;
          out.slope = progress ? lin->slope : 0;
        }
        break;
      }
      case CondTree::Kind::kTrue:
        out.kind = runtime::Formula::Kind::kTrue;
        break;
      case CondTree::Kind::kFalse:
        out.kind = runtime::Formula::Kind::kFalse;
        break;
      case CondTree::Kind::kAnd:
      case CondTree::Kind::kOr:
        out.kind = n.kind == CondTree::Kind::kAnd ? runtime::Formula::Kind::kAnd
                                                  : runtime::Formula::Kind::kOr;
        for (uint32_t c : n.children) out.children.push_back(self(self, c));
        break;
    }
    f.nodes.push_back(std::move(out));
    return static_cast<uint32_t>(f.nodes.size() - 1);
  };
  f.root = copy(copy, root);
  return f;
}

void SpecBuilder::emitTape() {
  std::vector<std::string> var_names = env_.joints.varNames();
  if (spec_.time.extended) var_names.push_back("t");  // docs/semantics.md 9: t is one more input
  spec_.tape =
      dag_.emit(outputs_, output_names_, static_cast<uint32_t>(var_names.size()), var_names);
  if (!frame_outputs_.empty()) {  // over q only: the frames do not depend on t
    const std::vector<std::string> q_names = env_.joints.varNames();
    result_.frames_tape =
        dag_.emit(frame_outputs_, frame_names_, static_cast<uint32_t>(q_names.size()), q_names);
  }
}

void SpecBuilder::computeHash() {
  // FNV-1a 64 over the spec text, the robot YAML and each override, 0-separated.
  uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 0x100000001b3ull;
    }
    h ^= 0;
    h *= 0x100000001b3ull;
  };
  mix(file_.text());
  mix(robot_text_);
  for (const ParamOverride& o : options_.overrides) mix(o.text);
  // Computed params: their values as bits (a different solver version may answer differently;
  // a recovery file must then not pass for this spec's).
  for (const auto& [name, answer] : result_.computed) {
    uint64_t bits = 0;
    std::memcpy(&bits, &answer.value, sizeof bits);
    mix(name + "=" + std::to_string(bits));
  }
  spec_.hash = h;
}

}  // namespace lc::lang
