#include "runtime/paths/ji_baseline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "runtime/optim/ji_target.h"
#include "runtime/paths/snap.h"

namespace lc::runtime {

namespace {

/// Seeds for the JI target search: centres of the cells of highest util_hi and of the cells
/// nearest to the start among those reaching the goal (deterministic: ties by id).
std::vector<std::vector<double>> jiSeeds(const CellTable& cells, std::span<const double> start,
                                         double goal) {
  const Lattice& lat = cells.lattice;
  std::vector<double> centre(static_cast<std::size_t>(lat.dims()));
  auto dist2 = [&](CellId c) {
    lat.centre(c, centre);
    double s = 0;
    for (std::size_t j = 0; j < centre.size(); ++j)
      s += (centre[j] - start[j]) * (centre[j] - start[j]);
    return s;
  };
  // The kTop best of each kind in one pass (both orders are total, so the picks and their
  // order are those of sorting every inside cell), without a per-cell list.
  constexpr std::size_t kTop = 8;
  const auto higher = [&](CellId a, CellId b) {
    return cells.util_hi[a] != cells.util_hi[b] ? cells.util_hi[a] > cells.util_hi[b] : a < b;
  };
  std::vector<CellId> by_util;                  // sorted by `higher`
  std::vector<std::pair<double, CellId>> near;  // ascending
  for (CellId c = 0; c < lat.cellCount(); ++c) {
    if (!cells.inside(c) || std::isnan(cells.util_hi[c])) continue;
    if (by_util.size() < kTop || higher(c, by_util.back())) {
      by_util.insert(std::upper_bound(by_util.begin(), by_util.end(), c, higher), c);
      if (by_util.size() > kTop) by_util.pop_back();
    }
    if (cells.util_hi[c] >= goal) {
      const std::pair<double, CellId> e(dist2(c), c);
      if (near.size() < kTop || e < near.back()) {
        near.insert(std::upper_bound(near.begin(), near.end(), e), e);
        if (near.size() > kTop) near.pop_back();
      }
    }
  }
  std::vector<CellId> picks = by_util;
  for (const auto& e : near) picks.push_back(e.second);
  std::vector<std::vector<double>> seeds;
  for (CellId c : picks) {
    lat.centre(c, centre);
    seeds.push_back(centre);
  }
  return seeds;
}

/// JI target: NLopt on the spec's util output, verified; position and goal distance if known.
void findTarget(const CompiledSpec& spec, const CellTable& cells, std::span<const double> start,
                PositionProbe& probe, PathsResult* r) {
  GradientEvaluator grad_eval(spec.tape);
  ValueEvaluator value_eval(spec.tape);
  std::vector<double> out(spec.tape.outputs.size());
  const std::size_t n = spec.joints.size();
  UtilFn util = [&](const double* q, double* grad) -> double {
    double v = kNaN;
    if (grad) {
      if (!grad_eval.eval({q, n}, spec.util_output, &v, {grad, n}).ok) return kNaN;
      return v;
    }
    if (!value_eval.eval({q, n}, out).ok) return kNaN;
    return out[spec.util_output];
  };
  std::vector<double> lo, hi;
  for (const JointSpec& j : spec.joints) {
    lo.push_back(j.lo);
    hi.push_back(j.hi);
  }
  if (!spec.baseline.target.empty()) {  // docs/semantics.md 7: the spec's target, as in 9
    JiTarget& t = r->ji_target;
    t.q = spec.baseline.target;
    t.util = util(t.q.data(), nullptr);
    t.ok = true;
    t.distance = 0;
    for (std::size_t j = 0; j < n; ++j) t.distance += (t.q[j] - start[j]) * (t.q[j] - start[j]);
    t.distance = std::sqrt(t.distance);
    t.goal_reached = t.util >= spec.horizon - spec.goal_tol;
    t.max_util = t.threshold = t.util;
    r->ji_target_from_spec = true;
  } else {
    JiTargetOptions options;
    options.horizon = spec.horizon;
    options.goal_tol = spec.goal_tol;
    r->ji_target = findJiTarget(util, lo, hi, start,
                                jiSeeds(cells, start, spec.horizon - spec.goal_tol), options);
  }
  if (!r->ji_target.ok) return;
  r->ji_target_position = probe.at(r->ji_target.q);
  if (spec.report.goal_mm && r->ji_target_position) {  // settings { goal = .. }
    const auto& x = *r->ji_target_position;
    const auto& g = *spec.report.goal_mm;
    r->ji_target_goal_distance_mm = std::hypot(x[0] - g[0], x[1] - g[1], x[2] - g[2]);
  }
}

std::vector<double> sampleSegment(std::span<const double> a, std::span<const double> b, int i,
                                  int steps) {
  const double t = steps > 1 ? static_cast<double>(i) / (steps - 1) : 0.0;
  std::vector<double> q(a.size());
  for (std::size_t j = 0; j < a.size(); ++j) q[j] = a[j] + t * (b[j] - a[j]);
  return q;
}

}  // namespace

void buildJi(const CompiledSpec& spec, const CellTable& cells, PositionProbe& probe,
             PathsResult* r) {
  const std::vector<double>& start = r->motion_start;
  findTarget(spec, cells, start, probe, r);
  if (!r->ji_target.ok) {
    r->warnings.push_back("joint-interpolated baseline: " + r->ji_target.message);
    return;
  }
  if (!r->ji_target.goal_reached && r->ji_target_from_spec) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "joint-interpolated baseline: the spec's target does not reach the goal "
                  "(utility %.6g of T = %g)",
                  r->ji_target.util, spec.horizon);
    r->warnings.push_back(buf);
  } else if (!r->ji_target.goal_reached) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the goal is out of reach within the joint limits: best utility %.6g (gap "
                  "%.3g to T = %g)",
                  r->ji_target.max_util, spec.horizon - r->ji_target.max_util, spec.horizon);
    std::string msg = buf;
    if (r->ji_target_goal_distance_mm) {
      std::snprintf(buf, sizeof buf, "; the JI target is %.1f mm from the goal",
                    *r->ji_target_goal_distance_mm);
      msg += buf;
    }
    r->warnings.push_back(msg);
  }
  const int steps = r->has_ft ? static_cast<int>(r->ft.size()) : kDefaultJiSteps;
  int snapped = 0, violations = 0;
  double worst_snap = 0;
  TaskProbe task(spec);
  for (int i = 0; i < steps; ++i) {
    PathStep s;
    s.q = sampleSegment(start, r->ji_target.q, i, steps);
    s.violates = task.violates(s.q, &s.sample_util);
    violations += s.violates ? 1 : 0;
    // Samples always snap (no snap_max): the baseline must be evaluated at every step.
    const SnapResult snap = snapToInside(cells, s.q, kInf, "JI sample", r->perf);
    if (!snap.ok) {
      r->warnings.push_back("joint-interpolated baseline: " + snap.message);
      r->ji.clear();
      return;
    }
    s.cell = snap.cell;
    s.in_cell = snap.contained;
    if (!snap.contained) {
      s.snap_distance = snap.centre_distance;
      if (!s.violates) {  // a violating sample lies in no inside cell anyway: counted below
        ++snapped;
        worst_snap = std::max(worst_snap, snap.box_distance_cells);
      }
    }
    r->ji.push_back(std::move(s));
  }
  if (snapped > 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%d of %d JI samples lie in no inside cell and are evaluated in the nearest "
                  "(at most %.3g cell widths outside it)",
                  snapped, steps, worst_snap);
    r->warnings.push_back(buf);
  }
  if (violations > 0) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%d of %d JI samples violate the task (the motion leaves the feasible set); "
                  "they count as L_w = 0, util = 0",
                  violations, steps);
    r->warnings.push_back(buf);
  }
}

}  // namespace lc::runtime
