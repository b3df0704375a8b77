#include "src/report/paper_experiment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "runtime/eval/tape_eval.h"

namespace lc::cli {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kJoints = 5;
/// Section 5: the goal g_p, d_max, n_d and the initial configuration (q1 = -171: the one whose
/// position is the paper's stated start position, docs/semantics.md 8).
constexpr std::array<double, 3> kGoal = {55, -430, 1472};
constexpr double kDmax = 1826;
constexpr int kNd = 20;
constexpr double kStartDeg[kJoints] = {-171, -171, 27, 153, -27};
constexpr std::array<double, 3> kStartPosition = {101.6, 155.7, 216.0};  // mm, one decimal
/// The Puma's joint limits (deg) of the paper's DH table, joints 1..5.
constexpr double kLimitsDeg[kJoints][2] = {
    {-160, 160}, {-225, 45}, {-45, 225}, {-110, 170}, {-100, 100}};

std::string fmtNumber(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string fmtPoint(const double* p, int n) {
  std::string s = "(";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + fmtNumber(p[i]);
  return s + ")";
}

/// The spec's position (mm) and util at q (radians), false when the tape fails there.
bool evalAt(runtime::ValueEvaluator& ev, const runtime::CompiledSpec& spec,
            const std::vector<double>& q, std::array<double, 3>* p, double* util) {
  std::vector<double> out(spec.tape.outputs.size());
  if (!ev.eval(q, out).ok) return false;
  for (int i = 0; i < 3; ++i) (*p)[i] = out[*spec.position_output + static_cast<uint32_t>(i)];
  *util = out[spec.util_output];
  return true;
}

/// Robot, joints, limits: the phrases of what differs.
void compareRobot(const runtime::CompiledSpec& spec, runtime::ValueEvaluator& ev,
                  std::vector<std::string>* diff) {
  bool joints = spec.joints.size() == kJoints;
  for (int j = 0; joints && j < kJoints; ++j) joints = spec.joints[j].robot_index == j;
  if (!joints) {
    diff->push_back("the task joints are not joints 1..5 of the robot");
    return;
  }
  for (int j = 0; j < kJoints; ++j) {
    const double lo = spec.joints[j].lo / kDeg, hi = spec.joints[j].hi / kDeg;
    if (std::abs(lo - kLimitsDeg[j][0]) > 1e-9 || std::abs(hi - kLimitsDeg[j][1]) > 1e-9) {
      diff->push_back("joint " + std::to_string(j + 1) + "'s limits are [" + fmtNumber(lo) + ", " +
                      fmtNumber(hi) + "] deg, the paper's [" + fmtNumber(kLimitsDeg[j][0]) + ", " +
                      fmtNumber(kLimitsDeg[j][1]) + "]");
    }
  }
  std::vector<double> q(kJoints);
  for (int j = 0; j < kJoints; ++j) q[j] = kStartDeg[j] * kDeg;
  std::array<double, 3> p{};
  double util = 0;
  if (!evalAt(ev, spec, q, &p, &util) ||
      std::hypot(p[0] - kStartPosition[0], p[1] - kStartPosition[1], p[2] - kStartPosition[2]) >
          0.1) {
    diff->push_back("the robot puts the paper's start configuration at " + fmtPoint(p.data(), 3) +
                    " mm, not the paper's (101.6, 155.7, 216) mm "
                    "(not the paper's Puma 560 kinematics)");
  }
}

/// The task: one constraint, util = prox(q) of eq. 13 with the paper's goal and d_max.
void compareTask(const runtime::CompiledSpec& spec, runtime::ValueEvaluator& ev,
                 std::vector<std::string>* diff) {
  const auto& nodes = spec.task.nodes;
  if (nodes.empty() || nodes[spec.task.root].kind != runtime::Formula::Kind::kLiteral) {
    std::size_t literals = 0;
    for (const auto& n : nodes) literals += n.kind == runtime::Formula::Kind::kLiteral;
    diff->push_back("the task has " + std::to_string(literals) +
                    " constraints, the paper's one (prox >= t, eq. 14)");
    return;
  }
  // Sample configurations spread over the limits (a fixed low-discrepancy sequence).
  double worst = 0;
  std::vector<double> q(kJoints);
  for (int k = 1; k <= 64; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      const double alpha = std::fmod(k * std::sqrt(2.0 + 3.0 * j), 1.0);
      q[j] = (kLimitsDeg[j][0] + alpha * (kLimitsDeg[j][1] - kLimitsDeg[j][0])) * kDeg;
    }
    std::array<double, 3> p{};
    double util = 0;
    if (!evalAt(ev, spec, q, &p, &util)) {
      worst = INFINITY;
      break;
    }
    const double prox =
        (kDmax - std::hypot(p[0] - kGoal[0], p[1] - kGoal[1], p[2] - kGoal[2])) / kDmax;
    worst = std::max(worst, std::abs(util - std::clamp(prox, 0.0, 1.0)));
  }
  if (!(worst <= 1e-9)) {
    diff->push_back(
        "the task's utility is not the paper's proximity (1826 - |p(q) - "
        "(55, -430, 1472)|) / 1826 (eq. 13-14): it differs by up to " +
        fmtNumber(worst) + " at sample configurations");
  }
}

}  // namespace

PaperComparison comparePaperExperiment(const runtime::CompiledSpec& spec) {
  PaperComparison c;
  c.declared = spec.report.reproduces == runtime::Reproduction::kPaperSection5;
  if (!c.declared) return c;
  std::vector<std::string>& diff = c.differences;
  if (!spec.position_output) {
    diff.push_back("the spec has no robot");
  } else {
    runtime::ValueEvaluator ev(spec.tape);
    compareRobot(spec, ev, &diff);
    if (spec.joints.size() == kJoints && spec.horizon == 1) compareTask(spec, ev, &diff);
  }
  if (spec.horizon != 1) {
    diff.push_back("the horizon is " + fmtNumber(spec.horizon) + ", the paper's 1");
  }
  if (!spec.report.goal_mm) {
    diff.push_back("the spec names no goal (settings { goal = .. })");
  } else if (*spec.report.goal_mm != kGoal) {
    diff.push_back("the goal is " + fmtPoint(spec.report.goal_mm->data(), 3) +
                   " mm, the paper's (55, -430, 1472)");
  }
  if (spec.report.distance_scale_mm != kDmax) {
    diff.push_back(std::isnan(spec.report.distance_scale_mm)
                       ? "the spec names no distance scale (settings { distance_scale = .. })"
                       : "the distance scale is " + fmtNumber(spec.report.distance_scale_mm) +
                             " mm, the paper's d_max = 1826");
  }
  // One n_d for every joint, as the paper has: a per-joint n_d is another experiment even when
  // its values are all 20.
  if (spec.grid.byJoint() || spec.grid.n_d != kNd || std::abs(spec.grid.origin + M_PI) > 1e-12) {
    diff.push_back("the lattice is " + spec.grid.ndText() + ", origin " +
                   fmtNumber(spec.grid.origin / kDeg) +
                   " deg; the paper's n_d = 20 (470,400 "
                   "cells), origin -180");
  }
  bool faults = spec.faults.size() == kJoints;
  for (int j = 0; faults && j < kJoints; ++j) {
    faults = spec.faults[j].kind == runtime::FaultSpec::Kind::kFrozen &&
             spec.faults[j].frozen == std::vector<int>{j};
  }
  if (!faults) diff.push_back("the faults are not frozen(1) .. frozen(5) (eq. 9)");
  if (!spec.perf.is_default) diff.push_back("perf is the spec's own, not eq. 15");
  if (spec.longevity != runtime::Longevity::kPaper) {
    diff.push_back("longevity is the guaranteed L_lo, not the paper's L");
  }
  bool start = spec.paths.size() == 1 && spec.paths[0].start.size() == kJoints;
  for (int j = 0; start && j < kJoints; ++j) {
    start = std::abs(spec.paths[0].start[j] / kDeg - kStartDeg[j]) <= 1e-9;
  }
  if (!start) diff.push_back("the path does not start at (-171, -171, 27, 153, -27) deg");
  if (!spec.paths.empty() && !spec.paths[0].end.empty()) {
    diff.push_back(
        "the path names its end ('to [..]'); the paper's goes to the cells of "
        "maximal perf");
  }
  if (!spec.baseline.joint_interpolated) diff.push_back("there is no JI baseline");
  return c;
}

}  // namespace lc::cli
