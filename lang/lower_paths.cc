// The `path` items and the `baseline`: start, end and target configurations as constant
// angles, the path settings, and the joint-limit checks on them.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "lang/spec_builder.h"

namespace lc::lang {

std::string degreesText(double rad) {
  return formatNumber(std::round(rad * 180 / std::numbers::pi * 1e9) / 1e9 + 0.0) + "deg";
}

namespace {

std::string joinedNumbers(const std::vector<int>& robot_of_task) {
  std::string out;
  for (std::size_t i = 0; i < robot_of_task.size(); ++i) {
    out += (i ? ", " : "") + std::to_string(robot_of_task[i] + 1);
  }
  return out;
}

}  // namespace

void SpecBuilder::lowerPaths() {
  std::vector<const PathItem*> seen;
  for (const PathItem* p : itemsOf<PathItem>("path", false)) {
    const auto dup = std::find_if(seen.begin(), seen.end(),
                                  [&](const PathItem* o) { return o->name.text == p->name.text; });
    if (dup != seen.end()) {
      error(p->name.range, "path '" + p->name.text + "' is declared twice");
      note((*dup)->name.range, "first declared here");
      continue;
    }
    seen.push_back(p);
    runtime::PathSpec path{p->name.text, {}, 2.0, file_.where(p->name.range.begin), {}, {}};
    const auto start =
        constantAngles(*p->start, "the start of path '" + p->name.text + "'", "a path start");
    const bool ok = start.has_value();
    if (ok) {
      path.start = *start;
      wrapContinuous(&path.start);
      warnOutsideLattice(*p->start, path.start, "the start of path '" + p->name.text + "'");
    }
    const bool end_ok = !p->end || lowerPathEnd(*p, &path);
    std::vector<const Setting*> keys;
    for (const Setting& s : p->options) {
      if (checkKey(s, {"snap_max", "max_speed", "sample_rate"}, "path", &keys)) {
        lowerPathSetting(s, &path);
      }
    }
    if (ok && end_ok) spec_.paths.push_back(std::move(path));
  }
}

// `to [..]` (docs/semantics.md 6): V0 is the inside cell holding the end, so the end must lie
// in the lattice; whether its cell is inside is known after the decomposition.
bool SpecBuilder::lowerPathEnd(const PathItem& p, runtime::PathSpec* path) {
  const std::string what = "the end of path '" + p.name.text + "'";
  auto end = constantAngles(*p.end, what, "a path end");
  if (end) wrapContinuous(&*end);
  if (!end || !warnOutsideLattice(*p.end, *end, what, true)) return false;
  if (spec_.time.extended) {
    error(p.end->range, what + " is named, but this spec is time-extended (" + spec_.time.reason +
                            "), whose FT path goes to the latest slice it can reach "
                            "(docs/semantics.md 9); a named end is for time-free specs");
    return false;
  }
  path->end = *end;
  path->end_where = file_.where(p.end->range.begin);
  return true;
}

void SpecBuilder::lowerPathSetting(const Setting& s, runtime::PathSpec* path) {
  // docs/trajectories.md: a time-extended trajectory is timed by its slices; max_speed only
  // maps the horizon to seconds when settings { horizon_s } does not.
  if (spec_.time.extended && s.key.text == "max_speed" && horizon_s_setting_ != nullptr) {
    diags_.warning(&file_, s.key.range,
                   "'max_speed' is not used: this spec is time-extended (" + spec_.time.reason +
                       "), and settings { horizon_s } times its trajectory by the slices "
                       "(docs/trajectories.md)");
  }
  if (s.key.text == "max_speed") {
    // docs/trajectories.md: an angle per second of trajectory time.
    const auto v = constantAngleSetting(s, "a path setting",
                                        "angle per second of trajectory time (e.g. 45deg)");
    if (v && !(*v > 0)) {
      settingError(
          s, "'max_speed' must be > 0 (a joint speed, deg per second), got " + degreesText(*v));
    } else if (v) {
      path->max_speed = *v;
    }
    return;
  }
  const auto x = constantSetting(s, "a path setting");
  if (s.key.text == "sample_rate") {
    if (x && (!(*x > 0) || !std::isfinite(*x) || *x > 1000)) {
      settingError(s,
                   "'sample_rate' must be in (0, 1000] (samples per second of trajectory time), "
                   "got " +
                       formatNumber(*x));
    } else if (x) {
      path->sample_rate = *x;
    }
    return;
  }
  if (x && (!(*x > 0) || !std::isfinite(*x))) {
    settingError(s, "'snap_max' must be > 0 (cell widths), got " + formatNumber(*x));
  } else if (x) {
    path->snap_max_cells = *x;
  }
}

std::optional<std::vector<double>> SpecBuilder::constantAngles(const Expr& e,
                                                               const std::string& what,
                                                               const char* construct) {
  const int n = env_.joints.taskCount();
  return constantAngleList(e, static_cast<std::size_t>(n), what,
                           "one per task joint (" + joinedNumbers(env_.joints.robot_of_task) + ")",
                           construct);
}

std::optional<std::vector<double>> SpecBuilder::constantAngleList(const Expr& e, std::size_t count,
                                                                  const std::string& what,
                                                                  const std::string& of,
                                                                  const char* construct) {
  LowerContext ctx{false, false, false, construct};
  const Value v = lowerer_->lower(e, nullptr, ctx);
  if (!v.ok()) return std::nullopt;
  if (!v.isVector() || v.rows != count || !isConstantValue(dag_, v)) {
    error(e.range,
          what + " must be a constant vector of " + std::to_string(count) + " angles, " + of +
              ", got " +
              (isConstantValue(dag_, v) ? v.shapePhrase() : "an expression of the joints"));
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Elem& el = v.elems[i];
    if (el.dim != Dim::kAngle && el.dim != Dim::kFree) {
      error(e.range, what + " is made of angles, but element " + std::to_string(i + 1) + " is " +
                         dimPhrase(el.dim));
      return std::nullopt;
    }
    double x = 0;
    dag_.isConstant(lowerer_->ops().withDim(el, Dim::kAngle).node, &x);
    out.push_back(x);
  }
  return out;
}

void SpecBuilder::wrapContinuous(std::vector<double>* angles) const {
  for (std::size_t i = 0; i < angles->size() && i < spec_.joints.size(); ++i) {
    double& x = (*angles)[i];
    if (!spec_.joints[i].continuous || !std::isfinite(x) ||
        (x >= -std::numbers::pi && x < std::numbers::pi))
      continue;
    x -= 2 * std::numbers::pi * std::floor((x + std::numbers::pi) / (2 * std::numbers::pi));
  }
}

bool SpecBuilder::warnOutsideLattice(const Expr& e, const std::vector<double>& angles,
                                     const std::string& what, bool is_error) {
  bool inside = true;
  for (std::size_t i = 0; i < angles.size() && i < spec_.joints.size(); ++i) {
    const runtime::JointSpec& j = spec_.joints[i];
    const double x = angles[i];
    if (x >= j.lo - 1e-12 && x <= j.hi + 1e-12) continue;
    inside = false;
    const bool literal = e.kind == ExprKind::kVector && e.args.size() == angles.size();
    const std::string named = "q[" + std::to_string(j.robot_index + 1) + "]";
    std::string message =
        what + " is outside the " + (joint_limits_ ? "joint limits: " : "lattice: ") +
        (j.name == named ? named : "joint '" + j.name + "' (" + named + ")") + " is at " +
        degreesText(x) + (joint_limits_ ? ", its limits are " : ", the lattice spans ") +
        degreesText(j.lo) + " to " + degreesText(j.hi) +
        (joint_limits_ ? "" : " (joint_limits = false)");
    const SourceRange at = literal ? e.arg(i).range : e.range;
    if (is_error) {
      diags_.error(&file_, at, std::move(message));
    } else {
      diags_.warning(&file_, at, std::move(message));
    }
  }
  return inside;
}

void SpecBuilder::lowerBaseline() {
  for (const BaselineItem* b : itemsOf<BaselineItem>("baseline", true)) {
    if (b->method.text == "joint_interpolated") {
      spec_.baseline = {true, {}, file_.where(b->method.range.begin)};
      if (b->target) {
        const auto target =
            constantAngles(*b->target, "the baseline's target", "a baseline target");
        if (target) {
          spec_.baseline.target = *target;
          wrapContinuous(&spec_.baseline.target);
          warnOutsideLattice(*b->target, *target, "the baseline's target");
        }
      }
      continue;
    }
    const std::string guess = closestName(b->method.text, {"joint_interpolated"});
    error(b->method.range, "unknown baseline '" + b->method.text + "'" +
                               (guess.empty() ? " (the baseline lcrun knows is joint_interpolated)"
                                              : "; did you mean '" + guess + "'?"));
  }
}

}  // namespace lc::lang
