#include "runtime/time/time_paths.h"

#include <algorithm>

#include "ir/units.h"
#include "runtime/eval/tape_eval.h"

namespace lc::runtime {

namespace {

/// One slice of the dynamic programme: its cells (ascending) with their best continuation's
/// sorted perf values (len each), cell changes and first move.
struct Layer {
  std::vector<CellId> cells;
  std::vector<double> lists;  ///< cells.size() * len, each ascending
  std::vector<uint32_t> changes;
  std::vector<int8_t> choice;
  int len = 0;

  int find(CellId c) const {
    const auto it = std::lower_bound(cells.begin(), cells.end(), c);
    return it != cells.end() && *it == c ? static_cast<int>(it - cells.begin()) : -1;
  }
  std::span<const double> list(int i) const {
    return {lists.data() + static_cast<std::size_t>(i) * len, static_cast<std::size_t>(len)};
  }
};

/// -1, 0, +1: a < b, equal, a > b in the sorted-minimum order (ascending lists of one length:
/// the larger value at the first difference wins).
int compareSorted(std::span<const double> a, std::span<const double> b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) return a[i] > b[i] ? 1 : -1;
  }
  return 0;
}

}  // namespace

StageResult computeTimePerf(const CompiledSpec& spec, const TimeTable& table,
                            const TimeRecoveryResult& rec, TimePerf* perf) {
  perf->custom.clear();
  if (spec.perf.is_default) return {};  // docs/semantics.md 9: perf = L_w, read when asked
  if (spec.perf.tape.n_vars != 5 || spec.perf.tape.outputs.size() != 1) {
    return {StageStatus::kError,
            spec.perf.where + ": a time-extended perf is one expression of Lw, util, t_lo, t_hi"};
  }
  perf->custom.assign(table.size(), kNaN);
  ValueEvaluator eval(spec.perf.tape);
  std::array<double, 5> x{};
  std::array<double, 1> out{};
  for (StId s = 0; s < table.size(); ++s) {
    if (table.status[s] != CellStatus::kInside) continue;
    const int k = table.sliceOf(s);
    const double lw = sliceEnd(table, rec.lw_last[s]);
    const double u = sliceEnd(table, rec.U.last[s]);
    x = {lw, u, u, table.tLo(k), table.tHi(k)};
    eval.eval(x, out);
    if (!std::isfinite(out[0])) {
      return {StageStatus::kError,
              spec.perf.where + ": perf is not a finite number at space-time cell " +
                  std::to_string(s) + " (Lw = " + std::to_string(lw) +
                  ", util = " + std::to_string(u) + ", slice " + std::to_string(k) + ")"};
    }
    perf->custom[s] = out[0];
  }
  return {};
}

std::vector<StId> bestTimePath(const TimeTable& table, const SliceRecursion& U,
                               const std::function<double(StId)>& perf, CellId start) {
  const Lattice& lat = table.lattice;
  const int K = U.last[table.id(start, 0)];
  if (K < 0) return {};
  auto usable = [&](CellId c, int k) { return table.inside(c, k) && U.last[table.id(c, k)] >= K; };
  // Forward: the cells reachable from the start at each slice (that can still reach K). Each
  // cell is taken once per slice (stamped), and every layer keeps exactly its cells: all layers
  // live until the path is read, so neither duplicates nor growth slack may stay in them.
  std::vector<Layer> layers(static_cast<std::size_t>(K) + 1);
  layers[0].cells = {start};
  std::vector<int32_t> stamp(lat.cellCount64(), -1);
  std::vector<CellId> next;
  for (int k = 0; k < K; ++k) {
    next.clear();
    for (CellId c : layers[k].cells) {
      for (int8_t code = 0; code <= maxMoveCode(lat.dims()); ++code) {
        const CellId s = applyMove(lat, c, code);
        if (s == kNoCell || stamp[s] == k + 1 || !usable(s, k + 1)) continue;
        stamp[s] = k + 1;
        next.push_back(s);
      }
    }
    std::sort(next.begin(), next.end());
    layers[k + 1].cells.assign(next.begin(), next.end());
  }
  std::vector<int32_t>().swap(stamp);
  std::vector<CellId>().swap(next);
  // Backward: each cell's best continuation to slice K.
  for (int k = K; k >= 0; --k) {
    Layer& L = layers[k];
    L.len = K - k + 1;
    L.lists.assign(L.cells.size() * static_cast<std::size_t>(L.len), 0);
    L.changes.assign(L.cells.size(), 0);
    L.choice.assign(L.cells.size(), kHopEnd);
    std::vector<double> cand(static_cast<std::size_t>(L.len));
    for (std::size_t i = 0; i < L.cells.size(); ++i) {
      const CellId c = L.cells[i];
      const double p = perf(table.id(c, k));
      double* mine = L.lists.data() + i * static_cast<std::size_t>(L.len);
      if (k == K) {
        mine[0] = p;
        continue;
      }
      const Layer& A = layers[k + 1];
      bool have = false;
      for (int8_t code = 0; code <= maxMoveCode(lat.dims()); ++code) {
        const CellId s = applyMove(lat, c, code);
        const int j = s == kNoCell ? -1 : A.find(s);
        if (j < 0) continue;
        const std::span<const double> tail = A.list(j);
        // cand = tail with p inserted, ascending.
        const auto pos = std::upper_bound(tail.begin(), tail.end(), p) - tail.begin();
        std::copy(tail.begin(), tail.begin() + pos, cand.begin());
        cand[pos] = p;
        std::copy(tail.begin() + pos, tail.end(), cand.begin() + pos + 1);
        const uint32_t ch = A.changes[j] + (code != kHopStay ? 1u : 0u);
        const int cmp = have ? compareSorted(cand, std::span<const double>(mine, L.len)) : 1;
        if (cmp > 0 || (cmp == 0 && ch < L.changes[i])) {
          std::copy(cand.begin(), cand.end(), mine);
          L.changes[i] = ch;
          L.choice[i] = code;
          have = true;
        }
      }
    }
    if (k < K) {  // the layer above is read no more: its lists go (the path needs its choices)
      std::vector<double>().swap(layers[k + 1].lists);
      std::vector<uint32_t>().swap(layers[k + 1].changes);
    }
  }
  std::vector<StId> path;
  CellId c = start;
  for (int k = 0; k <= K; ++k) {
    path.push_back(table.id(c, k));
    if (k == K) break;
    c = applyMove(lat, c, layers[k].choice[layers[k].find(c)]);
  }
  return path;
}

namespace {

void describe(const CompiledSpec& spec, const TimeTable& table, const TimeRecoveryResult& rec,
              const TimePerf& perf, ValueEvaluator& tape_eval, TimeStep* step) {
  const int n = table.lattice.dims();
  step->t_lo = table.tLo(step->k);
  step->t_hi = table.tHi(step->k);
  if (step->cell != kNoCell) {
    step->centre.resize(n);
    table.lattice.centre(step->cell, step->centre);
  }
  if (step->q.empty()) step->q = step->centre;
  if (!step->violates && step->cell != kNoCell) {
    const StId s = table.id(step->cell, step->k);
    step->U = sliceEnd(table, rec.U.last[s]);
    step->Lw = sliceEnd(table, rec.lw_last[s]);
    step->perf = perf.at(table, rec, s);
    step->worst_fault = rec.worst[s];
  } else {
    step->U = step->Lw = step->perf = 0;  // docs/semantics.md 7 / 9: a violation counts L_w = 0
  }
  if (spec.position_output && !step->q.empty()) {
    std::vector<double> x(step->q);
    x.push_back(std::isnan(step->t) ? step->t_lo : step->t);
    std::vector<double> out(spec.tape.outputs.size());
    tape_eval.eval(x, out);
    step->position = std::array<double, 3>{
        out[*spec.position_output], out[*spec.position_output + 1], out[*spec.position_output + 2]};
  }
}

double meanLw(const std::vector<TimeStep>& steps) {
  if (steps.empty()) return kNaN;
  double s = 0;
  for (const TimeStep& st : steps) s += st.Lw;
  return s / static_cast<double>(steps.size());
}

bool withinLimits(const CompiledSpec& spec, std::span<const double> q) {
  for (std::size_t j = 0; j < spec.joints.size(); ++j) {
    if (!(q[j] >= spec.joints[j].lo && q[j] <= spec.joints[j].hi)) return false;
  }
  return true;
}

void jiBaseline(const CompiledSpec& spec, const TimeTable& table, const TimeRecoveryResult& rec,
                const TimePerf& perf, ValueEvaluator& tape_eval, TimePathsResult* r) {
  const int n = table.lattice.dims();
  if (!spec.baseline.target.empty()) {
    r->ji_target = spec.baseline.target;
    r->ji_target_source = "spec";
  } else if (r->has_ft) {
    r->ji_target = r->ft.back().centre;
    r->ji_target_source = "ft_end";
  } else {
    r->ji_message =
        "no JI baseline: there is no FT path whose end it would share and the spec "
        "gives no 'baseline joint_interpolated to [..]'";
    return;
  }
  r->has_ji = true;
  std::vector<double> x(static_cast<std::size_t>(n) + 1), out(spec.tape.outputs.size());
  for (int k = 0; k < table.n_t; ++k) {
    TimeStep st;
    st.k = k;
    const double s = (k + 0.5) / table.n_t;
    st.t = (k + 0.5) * table.tau();
    st.q.resize(n);
    for (int j = 0; j < n; ++j) {
      st.q[j] = r->motion_start[j] + s * (r->ji_target[j] - r->motion_start[j]);
      x[j] = st.q[j];
    }
    x[n] = st.t;
    tape_eval.eval(x, out);
    const double phi = out[spec.phi_output];
    st.violates = !(phi <= 0) || !withinLimits(spec, st.q);
    const CellId home = table.lattice.containing(st.q);
    if (home != kNoCell && table.inside(home, k)) {
      st.cell = home;
    } else {
      // The slice's table for this snap only (one per slice held at once would be 17 bytes
      // per space-time cell: the paths stage's peak).
      const SnapResult snap = snapToInside(sliceTable(table, k), st.q, kInf, "JI step");
      st.cell = snap.ok ? snap.cell : kNoCell;
      st.in_cell = false;
      if (!snap.ok) {
        st.violates = true;  // no inside cell in the slice at all
      } else if (!st.violates) {
        ++r->ji_snapped;  // evaluated in the nearest inside cell (a failed snap is not one)
      }
    }
    r->ji_violations += st.violates;
    describe(spec, table, rec, perf, tape_eval, &st);
    r->ji.push_back(std::move(st));
  }
  r->ji_mean_Lw = meanLw(r->ji);
}

}  // namespace

TimePathsResult computeTimePaths(const CompiledSpec& spec, const TimeTable& table,
                                 const TimeRecoveryResult& rec, const RunControl& control) {
  (void)control;
  TimePathsResult r;
  r.status = computeTimePerf(spec, table, rec, &r.perf);
  if (!r.status.ok() || spec.paths.empty()) return r;
  const PathSpec& path = spec.paths[0];
  const CellTable slice0 = sliceTable(table, 0);
  // A start on a lattice plane lies in several cells: the one of best perf at slice 0 is taken
  // (docs/semantics.md 6), as the time-free run does.
  std::vector<double> perf0(slice0.status.size());
  for (CellId c = 0; c < perf0.size(); ++c) perf0[c] = r.perf.at(table, rec, table.id(c, 0));
  r.start_snap = snapToInside(slice0, path.start, path.snap_max_cells, "the start", perf0);
  if (!r.start_snap.ok) {
    r.status = {StageStatus::kError, path.where + ": " + r.start_snap.message};
    return r;
  }
  if (!r.start_snap.contained) r.warnings.push_back(r.start_snap.message);
  // The motion starts at the point of the start cell nearest to the given start (the shorter
  // way round along a continuous joint, docs/semantics.md 3).
  r.motion_start = nearestPointInCell(table.lattice, r.start_snap.cell, path.start);
  ValueEvaluator tape_eval(spec.tape);
  const std::vector<StId> cells = bestTimePath(
      table, rec.U, [&](StId s) { return r.perf.at(table, rec, s); }, r.start_snap.cell);
  r.has_ft = !cells.empty();
  r.ft_last_slice = static_cast<int>(cells.size()) - 1;
  for (StId s : cells) {
    TimeStep st;
    st.cell = table.cellOf(s);
    st.k = table.sliceOf(s);
    if (r.ft.empty()) st.q = r.motion_start;
    describe(spec, table, rec, r.perf, tape_eval, &st);
    r.ft.push_back(std::move(st));
  }
  if (r.has_ft && r.ft_last_slice + 1 < table.n_t) {
    r.ft_message = "the start reaches slice " + std::to_string(r.ft_last_slice) + " of " +
                   std::to_string(table.n_t - 1) + " at most: the task holds until t = " +
                   std::to_string(table.tHi(r.ft_last_slice)) + ", not to the horizon";
    r.warnings.push_back(r.ft_message);
  }
  r.ft_mean_Lw = meanLw(r.ft);
  if (spec.baseline.joint_interpolated) jiBaseline(spec, table, rec, r.perf, tape_eval, &r);
  return r;
}

}  // namespace lc::runtime
