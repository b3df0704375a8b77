// The `grid` block: n_d (one number or one per task joint), n_t, origin, containment and
// split_depth.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "lang/spec_builder.h"

namespace lc::lang {

void SpecBuilder::lowerGrid() {
  std::vector<const Setting*> seen;
  model_limits_.clear();
  for (const runtime::JointSpec& j : spec_.joints) model_limits_.emplace_back(j.lo, j.hi);
  ranged_.assign(spec_.joints.size(), nullptr);
  for (const GridItem* item : itemsOf<GridItem>("grid", true)) {
    for (const Setting& s : item->settings) {
      if (!checkKey(s, {"n_d", "n_t", "origin", "containment", "split_depth", "range"}, "grid",
                    &seen)) {
        continue;
      }
      const std::string& key = s.key.text;
      if (key == "range") {
        lowerRange(s);
        continue;
      }
      if (key == "containment") {
        const std::vector<std::string> modes = {"fast", "certified"};
        const std::string word = s.value->kind == ExprKind::kName ? s.value->text : "";
        if (word == "fast" || word == "certified") {
          spec_.grid.containment = word == "fast" ? runtime::ContainmentMode::kFast
                                                  : runtime::ContainmentMode::kCertified;
        } else {
          const std::string guess = word.empty() ? "" : closestName(word, modes);
          settingError(s, "containment must be 'fast' or 'certified'" +
                              (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
        }
        continue;
      }
      if (key == "origin") {
        const auto angle = constantAngleSetting(s, "a grid setting", "angle (e.g. -180deg)");
        if (!angle) continue;
        const double x = *angle;
        // Every origin has an equivalent within one turn (the lattice repeats every cell);
        // far ones only lose precision, down to no cells at all.
        if (!(std::abs(x) <= 2 * std::numbers::pi * (1 + 1e-12))) {
          settingError(s, "'origin' must be within one turn (-360deg to 360deg), got " +
                              formatNumber(x * 180 / std::numbers::pi) + "deg");
          continue;
        }
        spec_.grid.origin = x;
        continue;
      }
      const Value value = lowerSettingValue(s, "a grid setting");
      if (key == "n_d" && lowerNdList(s, value)) continue;
      const auto v = constantValue(s, value);
      if (!v) continue;
      const bool is_nd = key == "n_d", is_nt = key == "n_t";
      const double lo = is_nd || is_nt ? 1 : 0, hi = is_nd ? kMaxNd : is_nt ? 10000 : 30;
      if (*v != std::floor(*v) || *v < lo || *v > hi) {
        settingError(s, "'" + key + "' must be an integer " +
                            (is_nd   ? "from 1 to 100000 (cells per 360 deg)"
                             : is_nt ? "from 1 to 10000 (time slices of [0, T])"
                                     : "from 0 to 30 (bisection depth)") +
                            ", got " + formatNumber(*v));
        continue;
      }
      if (is_nt) {
        spec_.grid.n_t = static_cast<int>(*v);
        spec_.time.reason_where = file_.where(s.key.range.begin);
        continue;
      }
      (is_nd ? spec_.grid.n_d : spec_.grid.split_depth) = static_cast<int>(*v);
    }
  }
  if (set_n_d_) {  // `--set n_d=..` on a spec without a param n_d (checkOverrideNames)
    spec_.grid.n_d = set_n_d_->size() == 1 && !set_n_d_list_ ? (*set_n_d_)[0] : 0;
    spec_.grid.n_d_joints = set_n_d_list_ ? *set_n_d_ : std::vector<int>{};
  }
}

// `range q1 = [lo, hi]` (docs/language.md "Lattice ranges"): the lattice of that task joint
// spans [lo, hi] instead of its limits, and the run keeps the joint there; a range of a full
// turn or more wraps like a continuous joint's (docs/semantics.md 3).
void SpecBuilder::lowerRange(const Setting& s) {
  const auto task_name = [](std::size_t k) {  // q1, q2, ..: the task joints in order
    std::string name = std::to_string(k + 1);
    name.insert(name.begin(), 'q');
    return name;
  };
  int j = -1;
  for (std::size_t k = 0; k < spec_.joints.size(); ++k) {
    if (s.joint.text == spec_.joints[k].name || s.joint.text == task_name(k)) {
      j = static_cast<int>(k);
    }
  }
  if (j < 0) {
    std::vector<std::string> names;
    for (std::size_t k = 0; k < spec_.joints.size(); ++k) {
      names.push_back(task_name(k));
      names.push_back(spec_.joints[k].name);
    }
    const std::string guess = closestName(s.joint.text, names);
    error(s.joint.range, "'" + s.joint.text + "' is not a task joint (q1..q" +
                             std::to_string(spec_.joints.size()) + ", or a joint's name)" +
                             (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
    return;
  }
  if (const Setting* first = ranged_[static_cast<std::size_t>(j)]) {
    error(s.key.range,
          "joint '" + spec_.joints[static_cast<std::size_t>(j)].name + "' gets a second range");
    note(first->key.range, "first set here");
    return;
  }
  ranged_[static_cast<std::size_t>(j)] = &s;
  const auto ends =
      constantAngleList(*s.value, 2, "'range " + s.joint.text + "'", "[lo, hi]", "a grid setting");
  if (!ends) return;
  const double lo = (*ends)[0], hi = (*ends)[1];
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    settingError(s, "'range " + s.joint.text +
                        "' must go from a smaller angle to a larger one, got [" + degreesText(lo) +
                        ", " + degreesText(hi) + "]");
    return;
  }
  runtime::JointSpec& joint = spec_.joints[static_cast<std::size_t>(j)];
  if (hi - lo >= 2 * std::numbers::pi * (1 - 1e-12)) {  // a full turn: the lattice wraps
    joint.continuous = true;
    joint.lo = -std::numbers::pi;
    joint.hi = std::numbers::pi;
    return;
  }
  if (!joint.continuous && (lo < joint.lo || hi > joint.hi)) {
    diags_.warning(&file_, s.value->range,
                   "'range " + s.joint.text + "' goes beyond the joint's limits [" +
                       degreesText(joint.lo) + ", " + degreesText(joint.hi) +
                       "]: the lattice keeps to the limits there");
  }
  joint.lo = joint.continuous ? lo : std::max(joint.lo, lo);
  joint.hi = joint.continuous ? hi : std::min(joint.hi, hi);
  joint.continuous = false;
}

std::string SpecBuilder::ndValueError(double v, int joint) const {
  if (v == std::floor(v) && v >= 1 && v <= kMaxNd) return "";
  return (joint < 0 ? std::string("'n_d' must be an integer from 1 to 100000 (cells per 360 deg)")
                    : "n_d[" + std::to_string(joint + 1) +
                          "] must be an integer from 1 to 100000 (cells per 360 deg of joint '" +
                          spec_.joints[joint].name + "')") +
         ", got " + formatNumber(v);
}

std::string SpecBuilder::ndCountError(std::size_t values) const {
  if (values == spec_.joints.size()) return "";
  std::string names;
  for (const runtime::JointSpec& j : spec_.joints) names += (names.empty() ? "" : ", ") + j.name;
  return "'n_d' gives " + std::to_string(values) + " value" + (values == 1 ? "" : "s") +
         " but the spec has " + std::to_string(spec_.joints.size()) + " task joint" +
         (spec_.joints.size() == 1 ? "" : "s") + " (" + names +
         "): give one n_d per task joint, or one number for all";
}

// `n_d = [20, 20, 12]`: cells per 360 deg of each task joint (docs/semantics.md 3). False when
// the value is not a list (the scalar path handles it); true once handled, errors included.
bool SpecBuilder::lowerNdList(const Setting& s, const Value& v) {
  if (!v.ok() || v.isScalar()) return false;  // a scalar (or its error) goes the common way
  if (!v.isVector()) {
    settingError(s,
                 "'n_d' must be an integer or a vector of integers (one per task joint, e.g. "
                 "[20, 20, 12]), got " +
                     v.shapePhrase());
    return true;
  }
  if (const std::string e = ndCountError(v.size()); !e.empty()) {
    settingError(s, e);
    return true;
  }
  // Errors at the element when the value is written as a literal vector.
  const bool literal = s.value->kind == ExprKind::kVector && s.value->args.size() == v.size();
  std::vector<int> n_d;
  bool ok = true;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const Elem& e = v.elems[j];
    auto report = [&](const std::string& message) {
      ok = false;
      if (literal) {
        error(s.value->arg(j).range, message);
      } else {
        settingError(s, message);
      }
    };
    double x = 0;
    if (!dag_.isConstant(e.node, &x)) {
      report("n_d[" + std::to_string(j + 1) + "] must be a constant number");
    } else if (e.dim == Dim::kAngle || e.dim == Dim::kLength) {
      report("n_d[" + std::to_string(j + 1) + "] is a plain number (cells per 360 deg), not " +
             dimPhrase(e.dim));
    } else if (const std::string bad = ndValueError(x, static_cast<int>(j)); !bad.empty()) {
      report(bad);
    } else {
      n_d.push_back(static_cast<int>(x));
    }
  }
  if (ok) {
    spec_.grid.n_d = 0;
    spec_.grid.n_d_joints = std::move(n_d);
  }
  return true;
}

}  // namespace lc::lang
