#include "lang/robot_model.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "ir/compiled_spec.h"
#include "lang/robot_model_file.h"

namespace lc::lang {
namespace {

constexpr double kPi = std::numbers::pi;

const std::vector<std::string> kTopKeys = {"name", "units", "convention", "joints"};
const std::vector<std::string> kUnitKeys = {"length", "angle"};
const std::vector<std::string> kJointKeys = {"name", "d",   "a",      "alpha",
                                             "min",  "max", "offset", "continuous"};
const std::vector<std::string> kConventions = {"standard_dh", "modified_dh"};
const std::vector<std::string> kLengthUnits = {"mm", "m"};
const std::vector<std::string> kAngleUnits = {"deg", "rad"};

/// "a, b or c" (conjunction "or") / "a, b and c" (conjunction "and").
std::string joinNames(const std::vector<std::string>& names, const char* conjunction = "or") {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? std::string(" ") + conjunction + " " : ", ";
    out += names[i];
  }
  return out;
}

/// "; did you mean 'x'?" or " (expected a, b or c)": the tail of an "unknown ..." message.
std::string suggestion(const std::string& got, const std::vector<std::string>& valid) {
  const std::string best = closestName(got, valid);
  if (!best.empty()) return "; did you mean '" + best + "'?";
  return " (expected " + joinNames(valid) + ")";
}

/// How a node that is not what was expected reads in a message.
std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "an empty value";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      break;
  }
  constexpr std::size_t kMaxShown = 40;  // a 1 MB scalar must not become a 1 MB message
  std::string text = n.Scalar();
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown) + "...";
  return (n.Tag() == "!" ? "the string '" : "'") + text + "'";
}

/// Parses a YAML plain scalar as a decimal number. Returns nullopt if it is not one; a non-
/// finite result (.inf, .nan, 1e999) is returned as such for the caller to reject.
std::optional<double> parseNumber(const std::string& s) {
  static const std::set<std::string> kInf = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"};
  static const std::set<std::string> kNegInf = {"-.inf", "-.Inf", "-.INF"};
  static const std::set<std::string> kNan = {".nan", ".NaN", ".NAN"};
  if (kInf.count(s)) return HUGE_VAL;
  if (kNegInf.count(s)) return -HUGE_VAL;
  if (kNan.count(s)) return std::nan("");
  std::string_view v = s;
  if (!v.empty() && v[0] == '+') v.remove_prefix(1);
  if (v.empty() ||
      !(std::isdigit(static_cast<unsigned char>(v[0])) || v[0] == '.' || v[0] == '-')) {
    return std::nullopt;  // rejects from_chars' "inf", "nan", "infinity"
  }
  double out = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (end != v.data() + v.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) return v[0] == '-' ? -HUGE_VAL : HUGE_VAL;
  if (ec != std::errc()) return std::nullopt;
  return out;
}

/// True if a line of `text` starts with "KEY:" for a top-level key: then it is meant as a robot
/// YAML, and its errors may quote it.
bool namesATopKey(std::string_view text) {
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    for (const std::string& key : kTopKeys) {
      if (line.substr(0, key.size() + 1) == key + ":") return true;
    }
    start = end + 1;
  }
  return false;
}

/// The accepted entries of one mapping, and the valid keys that unknown keys were close to.
struct Entries {
  std::vector<std::pair<YAML::Node, YAML::Node>> kv;
  std::set<std::string> misspelt;
};

class Loader {
 public:
  Loader(const SourceFile& src, DiagnosticEngine& diags) : src_(src), diags_(diags) {}

  void load(RobotModel* out);

 private:
  SourceRange rangeOf(const YAML::Node& n) const;
  uint32_t offsetOf(const YAML::Mark& m) const;
  void error(const YAML::Node& at, std::string message) {
    errorAt(rangeOf(at), std::move(message));
  }
  void errorAt(SourceRange r, std::string message) {
    failed_ = true;  // the engine may drop it (error limit); the load still failed
    diags_.error(&src_, r, std::move(message));
  }

 public:
  bool failed() const { return failed_; }

 private:
  /// Key -> value of a mapping; reports unknown and duplicate keys.
  Entries entries(const YAML::Node& map, const std::vector<std::string>& valid,
                  const std::string& context);
  const YAML::Node* find(const Entries& kv, const std::string& key) const;
  const YAML::Node* require(const Entries& kv, const YAML::Node& map, const std::string& key,
                            const std::string& context);
  bool number(const YAML::Node& v, const std::string& key, const std::string& context, double* out);
  bool boolean(const YAML::Node& v, const std::string& key, const std::string& context, bool* out);
  bool string(const YAML::Node& v, const std::string& key, const std::string& context,
              std::string* out);
  void loadUnits(const YAML::Node& units);
  void loadConvention(const YAML::Node& v, RobotModel* out);
  void loadJoints(const YAML::Node& joints, RobotModel* out);
  bool loadJoint(const YAML::Node& j, std::size_t index, RobotJoint* out);

  const SourceFile& src_;
  DiagnosticEngine& diags_;
  double length_scale_ = 1.0;                      ///< to mm
  double angle_scale_ = std::numbers::pi / 180.0;  ///< to rad
  bool failed_ = false;
  /// (empty value, its key): an empty value has no text of its own, its key is shown instead.
  std::vector<std::pair<YAML::Node, YAML::Node>> empty_values_;
};

uint32_t Loader::offsetOf(const YAML::Mark& m) const {
  if (m.is_null() || m.line < 0 || m.column < 0) return 0;
  return src_.offsetOf(
      LineCol{static_cast<uint32_t>(m.line) + 1, static_cast<uint32_t>(m.column) + 1});
}

SourceRange Loader::rangeOf(const YAML::Node& n) const {
  if (n.IsDefined() && n.IsNull()) {
    for (const auto& [value, key] : empty_values_) {
      if (value.is(n)) return rangeOf(key);
    }
  }
  const uint32_t b = offsetOf(n.Mark());
  if (!n.IsScalar() || n.Mark().is_null()) return {b, b};
  const std::string_view rest = std::string_view(src_.text()).substr(b);
  const std::string_view line = rest.substr(0, rest.find('\n'));
  if (!line.empty() && (line[0] == '"' || line[0] == '\'')) {
    const std::size_t close = line.find(line[0], 1);
    if (close != std::string_view::npos) return {b, b + static_cast<uint32_t>(close + 1)};
  }
  if (line.substr(0, n.Scalar().size()) == n.Scalar()) {
    return {b, b + static_cast<uint32_t>(n.Scalar().size())};
  }
  return {b, b};
}

Entries Loader::entries(const YAML::Node& map, const std::vector<std::string>& valid,
                        const std::string& context) {
  Entries out;
  auto& kv = out.kv;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;  // a copy: it-> yields a temporary
    if (!key.IsScalar()) {
      error(key, "keys of " + context + " must be names, got " + describe(key));
      continue;
    }
    const std::string& k = key.Scalar();
    if (std::find(valid.begin(), valid.end(), k) == valid.end()) {
      error(key, "unknown key '" + k + "' in " + context + suggestion(k, valid));
      out.misspelt.insert(closestName(k, valid));
      continue;
    }
    const auto first =
        std::find_if(kv.begin(), kv.end(), [&](const auto& e) { return e.first.Scalar() == k; });
    if (first != kv.end()) {
      error(key, "duplicate key '" + k + "' in " + context);
      diags_.note(&src_, rangeOf(first->first), "'" + k + "' first given here");
      continue;
    }
    kv.emplace_back(key, it->second);
    if (kv.back().second.IsNull()) empty_values_.emplace_back(kv.back().second, key);
  }
  return out;
}

const YAML::Node* Loader::find(const Entries& kv, const std::string& key) const {
  for (const auto& [k, v] : kv.kv) {
    if (k.Scalar() == key) return &v;
  }
  return nullptr;
}

const YAML::Node* Loader::require(const Entries& kv, const YAML::Node& map, const std::string& key,
                                  const std::string& context) {
  const YAML::Node* v = find(kv, key);
  // A misspelt key was already reported with "did you mean": do not report it missing too.
  if (v == nullptr && !kv.misspelt.count(key)) {
    error(map, "missing key '" + key + "' in " + context);
  } else if (v == nullptr) {
    failed_ = true;
  }
  return v;
}

bool Loader::number(const YAML::Node& v, const std::string& key, const std::string& context,
                    double* out) {
  std::optional<double> x;
  if (v.IsScalar() && v.Tag() != "!") x = parseNumber(v.Scalar());
  if (!x) {
    error(v, "key '" + key + "' of " + context + " must be a number, got " + describe(v));
    return false;
  }
  if (!std::isfinite(*x)) {
    error(v, "key '" + key + "' of " + context + " must be finite, got " + describe(v));
    return false;
  }
  *out = *x;
  return true;
}

bool Loader::boolean(const YAML::Node& v, const std::string& key, const std::string& context,
                     bool* out) {
  if (!v.IsScalar() || v.Tag() == "!" || (v.Scalar() != "true" && v.Scalar() != "false")) {
    error(v, "key '" + key + "' of " + context + " must be true or false, got " + describe(v));
    return false;
  }
  *out = v.Scalar() == "true";
  return true;
}

bool Loader::string(const YAML::Node& v, const std::string& key, const std::string& context,
                    std::string* out) {
  if (!v.IsScalar() || v.Scalar().empty()) {
    error(v, "key '" + key + "' of " + context + " must be a name, got " + describe(v));
    return false;
  }
  *out = v.Scalar();
  return true;
}

void Loader::load(RobotModel* out) {
  YAML::Node root;
  try {
    root = YAML::Load(src_.text());
  } catch (const YAML::ParserException& e) {  // includes YAML::DeepRecursion
    if (!namesATopKey(src_.text())) {         // any text file: say what it is not, quoting nothing
      failed_ = true;
      diags_.error(nullptr, {},
                   robotFileName(src_) + " is not a robot YAML: it is not YAML (" + e.msg +
                       ") and no line starts with one of the keys " + joinNames(kTopKeys, "or"));
      return;
    }
    const uint32_t at = offsetOf(e.mark);
    errorAt({at, at}, "invalid YAML: " + e.msg);
    return;
  } catch (const YAML::Exception& e) {
    errorAt({0, 0}, "invalid YAML: " + e.msg);
    return;
  }
  const std::string ctx = "robot model";
  if (root.IsNull() || !root.IsDefined()) {
    errorAt({0, 0}, "robot model is empty (expected keys " + joinNames(kTopKeys, "and") + ")");
    return;
  }
  // A file that is no robot YAML at all (a top level that is not a mapping, or a mapping with
  // none of the keys) may be any file the spec named: say what it is not, quoting nothing.
  const auto known = [](const auto& entry) {
    return entry.first.IsScalar() &&
           std::find(kTopKeys.begin(), kTopKeys.end(), entry.first.Scalar()) != kTopKeys.end();
  };
  if (!root.IsMap() || std::none_of(root.begin(), root.end(), known)) {
    failed_ = true;
    const std::string what = root.IsMap()        ? "a mapping without any of them"
                             : root.IsSequence() ? "a list"
                                                 : "a single value";
    diags_.error(nullptr, {},
                 robotFileName(src_) +
                     " is not a robot YAML: a robot YAML is a "
                     "mapping with keys " +
                     joinNames(kTopKeys, "and") + ", this file is " + what);
    return;
  }
  const auto kv = entries(root, kTopKeys, ctx);
  if (const YAML::Node* n = require(kv, root, "name", ctx)) string(*n, "name", ctx, &out->name);
  if (const YAML::Node* u = require(kv, root, "units", ctx)) loadUnits(*u);
  if (const YAML::Node* c = require(kv, root, "convention", ctx)) loadConvention(*c, out);
  if (const YAML::Node* j = require(kv, root, "joints", ctx)) loadJoints(*j, out);
}

void Loader::loadUnits(const YAML::Node& units) {
  const std::string ctx = "units";
  if (!units.IsMap()) {
    error(units,
          "key 'units' of robot model must be a mapping like { length: mm, angle: deg }"
          ", got " +
              describe(units));
    return;
  }
  const auto kv = entries(units, kUnitKeys, ctx);
  std::string length, angle;
  if (const YAML::Node* l = require(kv, units, "length", ctx);
      l != nullptr && string(*l, "length", ctx, &length)) {
    if (length == "mm") {
      length_scale_ = 1.0;
    } else if (length == "m") {
      length_scale_ = 1000.0;
    } else {
      error(*l, "unknown length unit '" + length + "'" + suggestion(length, kLengthUnits));
    }
  }
  if (const YAML::Node* a = require(kv, units, "angle", ctx);
      a != nullptr && string(*a, "angle", ctx, &angle)) {
    if (angle == "deg") {
      angle_scale_ = std::numbers::pi / 180.0;
    } else if (angle == "rad") {
      angle_scale_ = 1.0;
    } else {
      error(*a, "unknown angle unit '" + angle + "'" + suggestion(angle, kAngleUnits));
    }
  }
}

void Loader::loadConvention(const YAML::Node& v, RobotModel* out) {
  std::string c;
  if (!string(v, "convention", "robot model", &c)) return;
  if (c == "standard_dh") {
    out->convention = DhConvention::kStandard;
  } else if (c == "modified_dh") {
    out->convention = DhConvention::kModified;
  } else {
    error(v, "unknown convention '" + c + "'" + suggestion(c, kConventions));
  }
}

void Loader::loadJoints(const YAML::Node& joints, RobotModel* out) {
  if (!joints.IsSequence()) {
    error(joints, "key 'joints' of robot model must be a list of joints, got " + describe(joints));
    return;
  }
  if (joints.size() == 0) {
    error(joints, "robot model has no joints");
    return;
  }
  std::vector<std::pair<std::string, YAML::Node>> seen;  // name -> its node, for duplicates
  for (std::size_t i = 0; i < joints.size(); ++i) {
    RobotJoint joint;
    const YAML::Node j = joints[i];
    if (!loadJoint(j, i, &joint)) continue;
    const YAML::Node name = j["name"];
    const auto first = std::find_if(seen.begin(), seen.end(),
                                    [&](const auto& e) { return e.first == joint.name; });
    if (first != seen.end()) {
      error(name, "duplicate joint name '" + joint.name + "'");
      diags_.note(&src_, rangeOf(first->second), "joint '" + joint.name + "' first defined here");
      continue;
    }
    seen.emplace_back(joint.name, name);
    out->joints.push_back(std::move(joint));
  }
  if (const std::string why = jointCountProblem(joints.size()); !why.empty()) {
    error(joints, "robot model has " + why);
  }
}

bool Loader::loadJoint(const YAML::Node& j, std::size_t index, RobotJoint* out) {
  std::string ctx = "joint " + std::to_string(index + 1);
  if (!j.IsMap()) {
    error(j, ctx + " must be a mapping with keys " + joinNames(kJointKeys, "and") + ", got " +
                 describe(j));
    return false;
  }
  // (A missing key yields an invalid node: IsDefined() is the only safe question to ask it.)
  if (const YAML::Node n = j["name"]; n.IsDefined() && n.IsScalar() && !n.Scalar().empty()) {
    ctx += " '" + n.Scalar() + "'";
  }
  const bool before = failed_;
  failed_ = false;
  const auto kv = entries(j, kJointKeys, ctx);
  if (const YAML::Node* n = require(kv, j, "name", ctx)) string(*n, "name", ctx, &out->name);
  double d = 0, a = 0, alpha = 0, lo = 0, hi = 0, offset = 0;
  const YAML::Node* v = nullptr;
  if ((v = require(kv, j, "d", ctx))) number(*v, "d", ctx, &d);
  if ((v = require(kv, j, "a", ctx))) number(*v, "a", ctx, &a);
  if ((v = require(kv, j, "alpha", ctx))) number(*v, "alpha", ctx, &alpha);
  bool continuous = false;
  if ((v = find(kv, "continuous"))) boolean(*v, "continuous", ctx, &continuous);
  const YAML::Node* min_node = nullptr;
  const YAML::Node* max_node = nullptr;
  if (continuous) {
    // A continuous joint has no limits (docs/semantics.md 3): limits beside it would either be
    // ignored or contradict it, so they are refused.
    for (const char* key : {"min", "max"}) {
      if (const YAML::Node* limit = find(kv, key)) {
        error(*limit, std::string("key '") + key + "' of " + ctx + " is not allowed: the joint " +
                          "is continuous (it turns freely; its lattice spans one turn and wraps "
                          "around, docs/semantics.md section 3); remove '" +
                          key + "', or drop 'continuous: true' to give it limits");
      }
    }
  } else {
    min_node = require(kv, j, "min", ctx);
    max_node = require(kv, j, "max", ctx);
  }
  const bool have_min = min_node != nullptr && number(*min_node, "min", ctx, &lo);
  const bool have_max = max_node != nullptr && number(*max_node, "max", ctx, &hi);
  if ((v = find(kv, "offset"))) number(*v, "offset", ctx, &offset);
  if (have_min && have_max && lo > hi) {
    error(*min_node, "min (" + min_node->Scalar() + ") is greater than max (" + max_node->Scalar() +
                         ") in " + ctx);
    diags_.note(&src_, rangeOf(*max_node), "max given here");
  } else if (have_min && have_max) {
    const std::string why = jointRangeProblem(out->name.empty() ? ctx : out->name,
                                              lo * angle_scale_, hi * angle_scale_);
    if (!why.empty()) error(*min_node, why);
  }
  const bool ok = !failed_;
  failed_ = failed_ || before;
  out->d = d * length_scale_;
  out->a = a * length_scale_;
  out->alpha = alpha * angle_scale_;
  out->theta_offset = offset * angle_scale_;
  out->continuous = continuous;
  out->min = continuous ? -kPi : lo * angle_scale_;
  out->max = continuous ? kPi : hi * angle_scale_;
  return ok;
}

}  // namespace

std::string jointRangeProblem(const std::string& name, double lo, double hi) {
  const double bound = kMaxJointTurns * 2 * kPi;
  if (std::fabs(lo) <= bound && std::fabs(hi) <= bound) return "";
  std::ostringstream s;
  s.precision(6);
  s << "the limits of joint '" << name << "' (" << lo << " .. " << hi
    << " rad) are too wide: lcrun takes joint limits within +-" << kMaxJointTurns << " turns (+-"
    << bound << " rad)";
  return s.str();
}

std::string jointCountProblem(std::size_t joints) {
  if (joints <= static_cast<std::size_t>(runtime::kMaxJoints)) return "";
  return std::to_string(joints) + " joints; lcrun handles at most " +
         std::to_string(runtime::kMaxJoints);
}

RigidTransform composeRigid(const RigidTransform& a, const RigidTransform& b) {
  RigidTransform out;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      double sum = 0;
      for (int j = 0; j < 3; ++j) sum += a.r[i * 3 + j] * b.r[j * 3 + k];
      out.r[i * 3 + k] = sum;
    }
    double t = a.t[i];
    for (int j = 0; j < 3; ++j) t += a.r[i * 3 + j] * b.t[j];
    out.t[i] = t;
  }
  return out;
}

bool loadRobotModel(const std::string& path, SourceFile* source, DiagnosticEngine& diags,
                    RobotModel* out) {
  std::string why;
  if (!SourceFile::load(path, source, &why)) {
    diags.error(nullptr, {}, "cannot open robot model '" + path + "'");
    return false;
  }
  return loadRobotModelText(*source, diags, out);
}

bool loadRobotModelText(const SourceFile& source, DiagnosticEngine& diags, RobotModel* out) {
  *out = RobotModel{};
  out->path = source.path();
  if (!checkRobotFileKind(source, RobotFormat::kYaml, diags)) return false;
  Loader loader(source, diags);
  loader.load(out);
  return !loader.failed();
}

}  // namespace lc::lang
