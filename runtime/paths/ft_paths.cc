#include "runtime/paths/ft_paths.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <numeric>

#include "ir/units.h"
#include "runtime/paths/ji_baseline.h"
#include "runtime/paths/perf.h"
#include "runtime/paths/probes.h"

namespace lc::runtime {

namespace {

/// Everything of a step but its perf (tracePaths sets it): centre, utilities, Lw, worst fault,
/// its recovery's endpoint, positions.
void describeStep(const CellTable& cells, const RecoveryResult& recovery, PositionProbe& probe,
                  PathStep* s) {
  const Lattice& lat = cells.lattice;
  const auto n = static_cast<std::size_t>(lat.dims());
  s->centre.resize(n);
  lat.centre(s->cell, s->centre);
  s->centre_deg.resize(n);
  lat.centreDeg(s->cell, s->centre_deg);
  if (s->q.empty()) {
    s->q = s->centre;
    s->q_deg = s->centre_deg;
  } else {
    s->q_deg.resize(n);
    for (std::size_t j = 0; j < n; ++j) s->q_deg[j] = degrees(s->q[j]);
  }
  if (s->violates) {  // docs/semantics.md 7 (revised): the configuration itself fails the task
    s->util_lo = s->util_hi = s->Lw = 0;  // perf 0 too (tracePaths)
    s->worst_fault = -1;
    s->position = probe.at(s->q);
    return;
  }
  s->util_lo = cells.util_lo[s->cell];
  s->util_hi = cells.util_hi[s->cell];
  s->Lw = s->cell < recovery.Lw.size() ? recovery.Lw[s->cell] : kNaN;
  s->worst_fault = s->cell < recovery.worst_fault.size() ? recovery.worst_fault[s->cell] : -1;
  s->position = probe.at(s->centre);
  if (s->worst_fault < 0) return;
  s->endpoint = recoveryEndpoint(lat, recovery, s->worst_fault, s->cell, &s->endpoint_hops);
  if (s->endpoint == kNoCell) return;
  s->endpoint_centre.resize(n);
  lat.centre(s->endpoint, s->endpoint_centre);
  s->endpoint_centre_deg.resize(n);
  lat.centreDeg(s->endpoint, s->endpoint_centre_deg);
  s->endpoint_position = probe.at(s->endpoint_centre);
}

}  // namespace

uint64_t estimatePathsBytes(const Lattice& lattice) {
  const uint64_t cells = lattice.cellCount64();
  // The search's arrays and heap, perf and its index, the path buffers: a bound. The label
  // store is checked as it grows (RunControl::memory_left, sortedMinDijkstra).
  const uint64_t per_cell = 8 + 4 + 4 + 8 + 16 + 1;  // ft_paths.h lists them
  constexpr uint64_t kHeapPage = 1u << 18;           // the frontier's one partly filled page
  return cells * per_cell + (64u << 10) + kHeapPage;
}

CellId recoveryEndpoint(const Lattice& lattice, const RecoveryResult& recovery, int fault, CellId c,
                        int* hops) {
  *hops = 0;
  if (fault < 0 || static_cast<std::size_t>(fault) >= recovery.faults.size()) return kNoCell;
  // eq. 11: follow next hops to the target.
  const CellId t = recovery.faults[static_cast<std::size_t>(fault)].target(lattice, c, hops);
  if (t == kNoCell) *hops = 0;
  return t;
}

namespace {

bool isOne(double Lw, double horizon, double goal_tol) {
  return !std::isnan(Lw) && Lw >= horizon - goal_tol;
}

void firstAndToEnd(const std::vector<PathStep>& p, double horizon, double goal_tol, int* first,
                   int* to_end) {
  *first = 0;
  *to_end = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (isOne(p[i].Lw, horizon, goal_tol)) {
      if (*first == 0) *first = static_cast<int>(i) + 1;
      if (*to_end == 0) *to_end = static_cast<int>(i) + 1;
    } else {
      *to_end = 0;
    }
  }
}

double meanLw(const std::vector<PathStep>& p) {
  double s = 0;
  int k = 0;
  for (const PathStep& st : p) {
    if (std::isnan(st.Lw)) continue;
    s += st.Lw;
    ++k;
  }
  return k ? s / k : kNaN;
}

/// "; joint 1 (waist) at -171 deg is outside its limits [-160, 160] deg" for every joint of q
/// outside the spec's joint limits, "" if none is.
std::string limitsNote(const CompiledSpec& spec, std::span<const double> q) {
  std::string note;
  for (std::size_t j = 0; j < spec.joints.size() && j < q.size(); ++j) {
    const JointSpec& js = spec.joints[j];
    if (q[j] >= js.lo && q[j] <= js.hi) continue;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "; joint %zu (%s) at %.6g deg is outside its limits [%.6g, %.6g] deg", j + 1,
                  js.name.c_str(), degrees(q[j]), degrees(js.lo), degrees(js.hi));
    note += buf;
  }
  return note;
}

/// The inside cell holding the path's named end (docs/semantics.md 6: V0 for `to [..]`; on a
/// lattice plane, the holding inside cell of best perf, ties by id). kNoCell and an error in
/// r->status when no inside cell's closed box holds it.
CellId locateEnd(const CompiledSpec& spec, const CellTable& cells, const PathSpec& ps,
                 PathsResult* r) {
  const SnapResult snap = snapToInside(cells, ps.end, 0.0, "path '" + ps.name + "' end", r->perf);
  if (snap.ok && snap.contained) return snap.cell;
  std::string why;
  const CellId holder = cells.lattice.containing(ps.end);
  if (holder == kNoCell) {
    why = "it lies in no cell of the lattice";
  } else {
    why = "the cell holding it, " + std::to_string(holder) + ", is " +
          (cells.status[holder] == CellStatus::kOutside
               ? std::string("outside the task")
               : std::string("unknown (its containment was not decided; a larger split_depth "
                             "or n_d may decide it)"));
  }
  std::string q;
  for (std::size_t j = 0; j < ps.end.size(); ++j) {
    char b[40];
    std::snprintf(b, sizeof b, "%s%.6g", j ? ", " : "", degreesMulFirst(ps.end[j]));
    q += b;
  }
  r->status = {StageStatus::kError,
               (ps.end_where.empty() ? "" : ps.end_where + ": ") + "the end of path '" + ps.name +
                   "', (" + q + ") deg, is in no inside cell: " + why + limitsNote(spec, ps.end)};
  return kNoCell;
}

/// FT part, before the search: snap the start (docs/semantics.md 6: on a lattice plane, the
/// holding inside cell of best perf) and set where both motions start.
void snapStart(const CompiledSpec& spec, const CellTable& cells, PathsResult* r) {
  const PathSpec& ps = spec.paths.front();
  r->start_snap =
      snapToInside(cells, ps.start, ps.snap_max_cells, "path '" + ps.name + "' start", r->perf);
  if (!r->start_snap.ok) {
    r->status = {StageStatus::kError, (ps.where.empty() ? "" : ps.where + ": ") +
                                          r->start_snap.message + limitsNote(spec, ps.start)};
    return;
  }
  const CellId start = r->start_snap.cell;
  if (r->start_snap.contained) {
    r->motion_start.assign(ps.start.begin(), ps.start.end());
  } else {
    r->warnings.push_back(r->start_snap.message + limitsNote(spec, ps.start) +
                          "; both motions start from the snapped cell");
    // docs/semantics.md 7 (revised): the point of the snapped cell nearest to the given start.
    r->motion_start = nearestPointInCell(cells.lattice, start, ps.start);
  }
}

/// FT part, after the search: `path` is the start cell's path read from the tree (empty: no FT
/// path, and why).
void buildFt(const CompiledSpec& spec, const CellTable& cells, const std::vector<uint32_t>& path,
             PathsResult* r) {
  const PathSpec& ps = spec.paths.front();
  const CellId start = r->start_snap.cell;
  if (path.empty()) {
    r->best_perf_reachable = componentOf(cells.lattice, r->perf, start, nullptr).max_perf;
    char buf[220];
    if (ps.end.empty()) {
      std::snprintf(buf, sizeof buf,
                    "no fault tolerant path: the start cell's component holds no V0 cell (max "
                    "perf %.6g; best perf reachable from the start %.6g)",
                    r->tree.max_perf, r->best_perf_reachable);
    } else {
      std::snprintf(buf, sizeof buf,
                    "no fault tolerant path: the path's end (cell %u) is not connected to the "
                    "start cell through inside cells (best perf reachable from the start %.6g)",
                    r->end_cell, r->best_perf_reachable);
    }
    r->ft_message = buf;
    return;
  }
  r->has_ft = true;
  for (std::size_t i = 0; i < path.size(); ++i) {
    PathStep s;
    s.cell = path[i];
    if (i == 0) {
      s.q = r->motion_start;
      s.in_cell = r->start_snap.contained;
      s.snap_distance = r->start_snap.contained ? 0 : r->start_snap.centre_distance;
    }
    r->ft.push_back(std::move(s));
  }
}

}  // namespace

PathSummary summarisePaths(const std::vector<PathStep>& ft, const std::vector<PathStep>& ji,
                           double horizon, double goal_tol) {
  PathSummary s;
  s.ft_mean_Lw = meanLw(ft);
  s.ji_mean_Lw = meanLw(ji);
  for (std::size_t i = 0; i < std::min(ft.size(), ji.size()); ++i) {
    const double gap = ft[i].Lw - ji[i].Lw;
    if (std::isnan(gap)) continue;
    if (s.max_Lw_gap_step == 0 || gap > s.max_Lw_gap) {  // first step of the largest gap
      s.max_Lw_gap = gap;
      s.max_Lw_gap_step = static_cast<int>(i) + 1;
    }
  }
  firstAndToEnd(ft, horizon, goal_tol, &s.ft_first_Lw1_step, &s.ft_Lw1_to_end_step);
  firstAndToEnd(ji, horizon, goal_tol, &s.ji_first_Lw1_step, &s.ji_Lw1_to_end_step);
  for (const PathStep& st : ji) s.ji_violations += st.violates ? 1 : 0;
  for (std::size_t i = 0; i < ft.size(); ++i) {
    if (std::isnan(ft[i].Lw)) continue;
    if (s.ft_best_Lw_step == 0 || ft[i].Lw > s.ft_best_Lw) s.ft_best_Lw = ft[i].Lw;
    if (s.ft_best_Lw_step == 0) s.ft_best_Lw_step = static_cast<int>(i) + 1;
  }
  // The first step whose Lw is the best within goal_tol (docs/semantics.md 6: values within the
  // tolerance are equal), so a dip after Lw = 1 - 1e-9 is not hidden by a later exact 1.
  for (std::size_t i = 0; i < ft.size(); ++i) {
    if (!std::isnan(ft[i].Lw) && ft[i].Lw >= s.ft_best_Lw - goal_tol) {
      s.ft_best_Lw_step = static_cast<int>(i) + 1;
      break;
    }
  }
  for (std::size_t i = static_cast<std::size_t>(std::max(s.ft_best_Lw_step, 1)); i < ft.size();
       ++i) {
    if (std::isnan(ft[i].Lw) || !(ft[i].Lw < s.ft_best_Lw - goal_tol)) continue;
    if (s.ft_dip_step == 0 || ft[i].Lw < s.ft_dip_Lw) {
      s.ft_dip_Lw = ft[i].Lw;
      s.ft_dip_step = static_cast<int>(i) + 1;
    }
  }
  return s;
}

namespace {

/// After the search, what reads perf (r->perf): the named end's perf, both paths' cells (the
/// JI samples are snapped by it) and each step's perf. The rest of the steps (describeStep)
/// reads Lw and the faults, which the pipeline's form makes again only after perf is freed.
void tracePaths(const CompiledSpec& spec, const CellTable& cells,
                const std::vector<uint32_t>& ft_cells, PathsResult* r) {
  if (r->end_cell != kNoCell) r->end_perf = r->perf[r->end_cell];
  if (spec.paths.empty()) {
    r->ft_message = "the spec has no path block: no fault tolerant path";
    return;
  }
  buildFt(spec, cells, ft_cells, r);
  if (!r->status.ok()) return;
  if (spec.baseline.joint_interpolated) {
    PositionProbe probe(spec);
    buildJi(spec, cells, probe, r);
  }
  for (std::vector<PathStep>* steps : {&r->ft, &r->ji}) {
    for (PathStep& s : *steps) s.perf = s.violates ? 0 : r->perf[s.cell];
  }
}

/// docs/semantics.md 6 (revised): without a named end, V0 is the best the start's component
/// holds; a better perf elsewhere is kept for the reports.
std::vector<uint32_t> startV0(const CompiledSpec& spec, const Lattice& lat, PathsResult* r) {
  StartComponentV0 sc = startComponentV0(lat, r->perf, r->start_snap.cell, spec.goal_tol);
  r->start_component = sc.start;
  r->elsewhere_perf = sc.elsewhere_perf;
  r->elsewhere_cells = sc.elsewhere_cells;
  return std::move(sc.v0);
}

/// Everything of the stage up to the steps' perf (tracePaths). With `release` perf is computed
/// in Lw's place (Lw and worst_fault are gone when it returns, whatever its status); the
/// caller makes them again.
PathsResult searchAndTrace(const CompiledSpec& spec, const CellTable& cells,
                           const RecoveryResult& recovery, RecoveryResult* release,
                           const RunControl& control) {
  PathsResult r;
  if (release) {
    // perf holds what the rest of the stage needs of Lw: it takes Lw's array (one cell's perf
    // reads only that cell's Lw), and worst_fault goes first.
    std::vector<int16_t>().swap(release->worst_fault);
    r.perf = std::move(release->Lw);
    release->Lw.clear();  // a moved-from vector is only valid: made empty
    r.status = computePerf(spec.perf, spec.horizon, spec.goal_tol, cells, r.perf, &r.perf);
  } else {
    r.status = computePerf(spec.perf, spec.horizon, spec.goal_tol, cells, recovery.Lw, &r.perf);
  }
  if (!r.status.ok()) return r;
  const Lattice& lat = cells.lattice;
  const PathSpec* named =
      spec.paths.empty() || spec.paths.front().end.empty() ? nullptr : &spec.paths.front();
  if (named && named->end.size() != spec.joints.size()) {
    r.status = {StageStatus::kError, named->end_where + ": the end has " +
                                         std::to_string(named->end.size()) + " values for " +
                                         std::to_string(spec.joints.size()) + " joints"};
    return r;
  }
  const bool ft_block = !spec.paths.empty();
  if (ft_block && spec.paths.front().start.size() != spec.joints.size()) {
    r.status = {StageStatus::kError, spec.paths.front().where + ": the start has " +
                                         std::to_string(spec.paths.front().start.size()) +
                                         " values for " + std::to_string(spec.joints.size()) +
                                         " joints"};
    return r;
  }
  CellId end_cell = kNoCell;
  if (named) {
    // docs/semantics.md 6: a named end is V0 alone.
    r.end_cell = end_cell = locateEnd(spec, cells, *named, &r);
    if (r.end_cell == kNoCell) return r;
  }
  std::vector<uint32_t> v0;
  if (ft_block) {  // the start's snap reads perf: before the search frees it
    snapStart(spec, cells, &r);
    if (!r.status.ok()) return r;
    if (!named) v0 = startV0(spec, lat, &r);
  }
  // The search reads perf as an index into its distinct values: perf itself (8 bytes per
  // cell) is dropped meanwhile and made again from the index after it (the same values).
  PerfIndex index = indexPerf(r.perf);
  std::vector<double>().swap(r.perf);
  // The stage reads the FT path and the reached count only: no settle order, no ranks.
  constexpr TreeParts kPathOnly{.order = false, .ranks = false};
  if (named) {
    r.tree = sortedMinDijkstraFrom(index, latticeNeighbours(lat), 2 * lat.dims(),
                                   std::span<const uint32_t>(&end_cell, 1), &control, kPathOnly);
  } else if (ft_block) {
    r.tree = sortedMinDijkstraFrom(index, latticeNeighbours(lat), 2 * lat.dims(), v0, &control,
                                   kPathOnly);
  } else {
    // docs/semantics.md 6 (revised): V0 ties within goal_tol.
    r.tree = sortedMinDijkstra(index, latticeNeighbours(lat), 2 * lat.dims(), &control,
                               spec.goal_tol, kPathOnly);
  }
  if (!r.tree.status.ok()) {
    r.status = r.tree.status;
    return r;
  }
  std::vector<uint32_t> ft_cells;
  if (ft_block) ft_cells = pathToV0(r.tree, r.start_snap.cell);
  // The pipeline reads only the FT path from the tree: its arrays go first.
  if (release) releasePathArrays(&r);
  r.perf = expandPerf(index);
  index = PerfIndex();  // frees it
  tracePaths(spec, cells, ft_cells, &r);
  return r;
}

/// computePaths; with `release`, its Lw and worst_fault are freed during the search and rebuilt.
PathsResult pathsStage(const CompiledSpec& spec, const CellTable& cells,
                       const RecoveryResult& recovery, RecoveryResult* release,
                       const RunControl& control) {
  PathsResult r = searchAndTrace(spec, cells, recovery, release, control);
  if (release) {
    // The steps hold their perf: perf and the tree go before Lw and worst_fault are made
    // again (on every outcome: the run reports them).
    releasePathArrays(&r);
    combineWorstCase(cells.lattice, release, spec.longevity);
  }
  if (!r.status.ok() || spec.paths.empty()) return r;
  PositionProbe probe(spec);
  for (PathStep& s : r.ft) describeStep(cells, recovery, probe, &s);
  for (PathStep& s : r.ji) describeStep(cells, recovery, probe, &s);
  r.summary = summarisePaths(r.ft, r.ji, spec.horizon, spec.goal_tol);
  if (r.has_ft) {
    r.ft_end = describeFtEnd(spec, cells.lattice, r.ft.back().cell, spec.paths.front().end,
                             r.ft.back().Lw, probe);
  }
  return r;
}

}  // namespace

void releasePathArrays(PathsResult* r) {
  std::vector<double>().swap(r->perf);
  std::vector<uint32_t>().swap(r->tree.parent);
  std::vector<int32_t>().swap(r->tree.rank);
  std::vector<uint32_t>().swap(r->tree.order);
}

PathsResult computePaths(const CompiledSpec& spec, const CellTable& cells,
                         const RecoveryResult& recovery, const RunControl& control) {
  return pathsStage(spec, cells, recovery, nullptr, control);
}

PathsResult computePathsReleasing(const CompiledSpec& spec, const CellTable& cells,
                                  RecoveryResult* recovery, const RunControl& control) {
  return pathsStage(spec, cells, *recovery, recovery, control);
}

}  // namespace lc::runtime
