#include "runtime/recovery/recovery.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <string>

#include "ir/check.h"
#include "ir/units.h"
#include "runtime/exec/work_pool.h"

namespace lc::runtime {

namespace {

/// The slices of a fault: cells with fixed coordinates on the frozen joints (eq. 10), spanning
/// the free joints. A static fault is the degenerate case with no frozen joint: one slice.
struct SliceShape {
  std::vector<int> frozen;     ///< ascending
  std::vector<int> free_axes;  ///< ascending: the moves allowed in a slice
  uint64_t count = 1;          ///< number of slices
  uint64_t size = 1;           ///< cells per slice
};

SliceShape sliceShape(const Lattice& lattice, std::span<const int> frozen) {
  SliceShape shape;
  shape.frozen.assign(frozen.begin(), frozen.end());
  for (int j = 0; j < lattice.dims(); ++j) {
    const auto n = static_cast<uint64_t>(lattice.axis(j).count);
    if (std::find(frozen.begin(), frozen.end(), j) != frozen.end()) {
      shape.count *= n;
    } else {
      shape.free_axes.push_back(j);
      shape.size *= n;
    }
  }
  return shape;
}

/// Face neighbours without divisions: per cell two bits per joint, "on the lower border" and
/// "on the upper border", built in one pass over the lattice. Lattices of more than 16 joints
/// fall back to Lattice::neighbour. On a wrapping axis (a continuous joint) a border step goes
/// across the seam to the other end of the turn, as Lattice::neighbour does.
class FaceSteps {
 public:
  explicit FaceSteps(const Lattice& lattice) : lattice_(lattice) {
    const int dims = lattice.dims();
    if (dims > 16) return;
    for (int j = 0; j < dims; ++j) {
      stride_[j] = lattice.stride(j);
      const LatticeAxis& ax = lattice.axis(j);
      seam_[j] = ax.wraps && ax.count > 1 ? static_cast<uint64_t>(ax.count - 1) * stride_[j] : 0;
    }
    border_.resize(lattice.cellCount());
    std::vector<int32_t> x(static_cast<std::size_t>(dims), 0);  // odometer, last joint fastest
    for (std::size_t c = 0; c < border_.size(); ++c) {
      uint32_t bits = 0;
      for (int j = 0; j < dims; ++j) {
        if (x[j] == 0) bits |= 1u << (2 * j);
        if (x[j] == lattice.axis(j).count - 1) bits |= 2u << (2 * j);
      }
      border_[c] = bits;
      for (int j = dims - 1; j >= 0 && ++x[j] == lattice.axis(j).count; --j) x[j] = 0;
    }
  }
  /// The face neighbour along joint j in direction dir (-1 or +1), or kNoCell at the border.
  CellId neighbour(CellId c, int j, int dir) const {
    if (border_.empty()) return lattice_.neighbour(c, j, dir);
    if (border_[c] & ((dir > 0 ? 2u : 1u) << (2 * j))) {
      if (seam_[j] == 0) return kNoCell;
      return dir > 0 ? static_cast<CellId>(c - seam_[j]) : static_cast<CellId>(c + seam_[j]);
    }
    return dir > 0 ? static_cast<CellId>(c + stride_[j]) : static_cast<CellId>(c - stride_[j]);
  }

 private:
  const Lattice& lattice_;
  uint64_t stride_[16] = {};
  uint64_t seam_[16] = {};  ///< (count - 1) * stride on a wrapping axis of 2+ cells, else 0
  std::vector<uint32_t> border_;
};

/// Everything the slices of one fault share. Slices touch disjoint cells, so the per-cell
/// arrays are written by several threads without locks.
struct FaultContext {
  const CellTable* table = nullptr;
  const FaceSteps* steps = nullptr;
  const uint8_t* active = nullptr;  ///< cells of the fault's graph (inside, or inside FCT|w)
  const SliceShape* shape = nullptr;
  FaultMotions* out = nullptr;  ///< its codes (the targets are gathered after the slices)
  uint32_t* parent = nullptr;   ///< union-find forest, then each cell's component's best cell
                                ///< (its maximum util_hi, the lowest id on ties) (scratch, N_c)
  int32_t* dist = nullptr;      ///< BFS distance to the nearest target (scratch, N_c)
};

/// Per-thread buffers sized to one slice, reused for every slice the thread runs.
struct SliceBuffers {
  std::vector<CellId> cells;  ///< the slice's cells in increasing id order
  std::vector<CellId> queue;  ///< BFS queue
};

/// The cells of slice s in increasing id order: the frozen coordinates come from s (mixed
/// radix, last frozen joint fastest), the free ones run through their whole range.
void sliceCells(const Lattice& lattice, const SliceShape& shape, uint64_t s,
                std::vector<CellId>* cells) {
  uint64_t base = 0;
  for (int k = static_cast<int>(shape.frozen.size()) - 1; k >= 0; --k) {
    const int j = shape.frozen[k];
    const auto n = static_cast<uint64_t>(lattice.axis(j).count);
    base += (s % n) * lattice.stride(j);
    s /= n;
  }
  cells->resize(shape.size);
  const std::size_t nf = shape.free_axes.size();
  std::vector<int32_t> x(nf, 0);  // odometer over the free joints, last one fastest
  uint64_t id = base;
  for (uint64_t i = 0; i < shape.size; ++i) {
    (*cells)[i] = static_cast<CellId>(id);
    for (int k = static_cast<int>(nf) - 1; k >= 0; --k) {
      const int j = shape.free_axes[k];
      if (++x[k] < lattice.axis(j).count) {
        id += lattice.stride(j);
        break;
      }
      id -= static_cast<uint64_t>(x[k] - 1) * lattice.stride(j);
      x[k] = 0;
    }
  }
}

uint32_t findRoot(uint32_t* parent, uint32_t c) {
  while (parent[c] != c) {
    parent[c] = parent[parent[c]];  // path halving
    c = parent[c];
  }
  return c;
}

/// Links the larger root under the smaller, so every root is its component's lowest cell id.
void unite(uint32_t* parent, uint32_t a, uint32_t b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a < b)
    parent[b] = a;
  else if (b < a)
    parent[a] = b;
}

/// Paper 4.3 line 1: connected components of the slice by union-find over face edges. Returns
/// the number of components; leaves parent[c] = the best cell of c's component: the first (by
/// id) of maximum util_hi, so util_hi[parent[c]] is the component's max util_hi.
uint32_t sliceComponents(const FaultContext& ctx, std::span<const CellId> cells) {
  for (const CellId c : cells) {
    if (!ctx.active[c]) continue;  // its code stays kCodeNotApplicable
    ctx.parent[c] = c;
    // Cells come in increasing id order: a neighbour with a smaller id is already in the
    // forest. That is the -1 neighbour, or across a wrapping axis's seam the +1 neighbour of
    // the last cell (the first cell of the turn).
    for (const int j : ctx.shape->free_axes) {
      for (const int dir : {-1, +1}) {
        const CellId n = ctx.steps->neighbour(c, j, dir);
        if (n != kNoCell && n < c && ctx.active[n]) unite(ctx.parent, n, c);
      }
    }
  }
  uint32_t components = 0;
  const std::vector<double>& util_hi = ctx.table->util_hi;
  for (const CellId c : cells) {  // increasing ids: a root comes before its component
    if (!ctx.active[c]) continue;
    const uint32_t r = findRoot(ctx.parent, c);
    ctx.parent[c] = r;
    if (r == c) {
      ctx.dist[c] = static_cast<int32_t>(c);  // the root's best cell so far (dist is free yet)
      ++components;
    } else if (util_hi[c] > util_hi[static_cast<CellId>(ctx.dist[r])]) {
      ctx.dist[r] = static_cast<int32_t>(c);
    }
  }
  // Every cell points at its component's best cell; a root reads its own entry before it
  // changes, later cells read the root's dist, which this pass does not touch.
  for (const CellId c : cells) {
    if (ctx.active[c]) ctx.parent[c] = static_cast<uint32_t>(ctx.dist[ctx.parent[c]]);
  }
  return components;
}

/// Paper 4.3 lines 2-4 and eq. 11: targets of every component, then one breadth-first search
/// from all of them. A cell's next hop is its first neighbour (joint ascending, -1 before +1)
/// one step closer to a target; every cell of level d-1 is labelled before any cell of level d
/// is popped. The hop is stored as its code (nextHopCode, the recovery file's).
void sliceRecovery(const FaultContext& ctx, std::span<const CellId> cells,
                   std::vector<CellId>* queue) {
  FaultMotions& out = *ctx.out;
  const Lattice& lattice = ctx.table->lattice;
  queue->clear();
  for (const CellId c : cells) {
    if (!ctx.active[c]) continue;
    // L(c, w) = the component's max util_hi; targets are the cells within the tolerance of it.
    if (ctx.table->util_hi[c] >= ctx.table->util_hi[ctx.parent[c]] - kTargetTolerance) {
      out.code[c] = kCodeTarget;
      ctx.dist[c] = 0;
      queue->push_back(c);
    } else {
      ctx.dist[c] = -1;
    }
  }
  for (std::size_t head = 0; head < queue->size(); ++head) {
    const CellId v = (*queue)[head];
    const int32_t d = ctx.dist[v];
    bool need_next = d > 0;
    for (const int j : ctx.shape->free_axes) {
      for (const int dir : {-1, +1}) {
        const CellId n = ctx.steps->neighbour(v, j, dir);
        if (n == kNoCell || !ctx.active[n]) continue;
        if (ctx.dist[n] < 0) {
          ctx.dist[n] = d + 1;
          queue->push_back(n);
        } else if (need_next && ctx.dist[n] == d - 1) {
          // eq. 11: L and L_lo are those of the target the hops lead to
          LC_CHECK(nextHopCode(lattice, v, static_cast<int32_t>(n), &out.code[v]),
                   "recovery: next hop of cell " + std::to_string(v) + " is not a face neighbour");
          need_next = false;
        }
      }
    }
  }
}

StageResult checkTable(const CellTable& table) {
  const std::size_t n = table.lattice.cellCount();
  if (table.lattice.cellCount64() > 0x7fffffffu) {
    return {StageStatus::kError, "recovery: the lattice has more than 2^31 cells"};
  }
  if (table.status.size() != n || table.util_lo.size() != n || table.util_hi.size() != n) {
    return {StageStatus::kError, "recovery: the cell table's arrays do not match its lattice"};
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (table.status[c] == CellStatus::kInside &&
        !(std::isfinite(table.util_lo[c]) && std::isfinite(table.util_hi[c]))) {
      return {StageStatus::kError,
              "recovery: inside cell " + std::to_string(c) + " has no finite util_lo/util_hi"};
    }
  }
  return {};
}

StageResult checkFrozen(const Lattice& lattice, std::span<const int> frozen) {
  for (std::size_t k = 0; k < frozen.size(); ++k) {
    if (frozen[k] < 0 || frozen[k] >= lattice.dims() || (k > 0 && frozen[k] <= frozen[k - 1])) {
      return {StageStatus::kError,
              "recovery: frozen joints must be distinct task joints in "
              "ascending order (0-based, < " +
                  std::to_string(lattice.dims()) + ")"};
    }
  }
  return {};
}

}  // namespace

struct RecoveryWorkspace::Impl {
  explicit Impl(const CellTable& t)
      : table(t), check(checkTable(t)), steps(t.lattice), inside(t.status.size()) {
    for (std::size_t c = 0; c < inside.size(); ++c) inside[c] = t.inside(static_cast<CellId>(c));
    // Not value-initialised: every slice writes its own cells before reading them.
    parent.reset(new uint32_t[t.status.size()]);
    dist.reset(new int32_t[t.status.size()]);
  }
  const CellTable& table;
  StageResult check;
  FaceSteps steps;
  std::vector<uint8_t> inside;
  std::unique_ptr<uint32_t[]> parent;  ///< union-find forest
  std::unique_ptr<int32_t[]> dist;     ///< BFS distance to the nearest target
};

RecoveryWorkspace::RecoveryWorkspace(const CellTable& table)
    : impl_(std::make_unique<Impl>(table)) {}
RecoveryWorkspace::~RecoveryWorkspace() = default;

namespace {

/// Runs every slice of one fault over the active cells, into its codes, then gathers the
/// targets (ascending) with their L (the component's max util_hi) and L_lo (their util_lo).
/// `progress` counts finished slices. The sums are left to combineWorstCase.
StageResult recoverSlices(RecoveryWorkspace::Impl& ws, const uint8_t* active,
                          const SliceShape& shape, const RunControl& control,
                          ProgressCounter* progress, FaultMotions* out) {
  const CellTable& table = ws.table;
  const std::size_t n = table.lattice.cellCount();
  *out = FaultMotions{};
  out->code.assign(n, kCodeNotApplicable);
  FaultContext ctx{&table, &ws.steps, active, &shape, out, ws.parent.get(), ws.dist.get()};
  std::atomic<uint32_t> components{0};
  const bool finished = forEachIndexParallel(
      shape.count, control, [] { return SliceBuffers{}; },
      [&](SliceBuffers& buf, uint64_t s) {
        sliceCells(table.lattice, shape, s, &buf.cells);
        components += sliceComponents(ctx, buf.cells);
        buf.queue.reserve(shape.size);
        sliceRecovery(ctx, buf.cells, &buf.queue);
        if (progress) progress->add(1);
      });
  if (!finished) return control.stopResult("recovery");
  out->components = components.load();
  for (std::size_t c = 0; c < n; ++c) {
    if (!active[c]) continue;
    ++out->applicable;
    if (out->code[c] != kCodeTarget) continue;
    out->targets.push_back(static_cast<CellId>(c));
    out->target_L.push_back(table.util_hi[ws.parent[c]]);
    out->target_L_lo.push_back(table.util_lo[c]);
  }
  return {};
}

/// The caller's workspace if it belongs to this table, else a fresh one in *local.
RecoveryWorkspace::Impl& workspaceFor(const CellTable& table, RecoveryWorkspace* given,
                                      std::unique_ptr<RecoveryWorkspace>* local) {
  if (given && &given->impl().table == &table) return given->impl();
  *local = std::make_unique<RecoveryWorkspace>(table);
  return (*local)->impl();
}

}  // namespace

StageResult recoverFrozen(const CellTable& table, std::span<const int> frozen,
                          const RunControl& control, FaultMotions* out, ProgressCounter* progress,
                          RecoveryWorkspace* workspace) {
  if (StageResult r = checkFrozen(table.lattice, frozen); !r.ok()) return r;
  std::unique_ptr<RecoveryWorkspace> local;
  RecoveryWorkspace::Impl& ws = workspaceFor(table, workspace, &local);
  if (!ws.check.ok()) return ws.check;
  const SliceShape shape = sliceShape(table.lattice, frozen);
  return recoverSlices(ws, ws.inside.data(), shape, control, progress, out);
}

StageResult recoverInRegion(const CellTable& table, const std::vector<uint8_t>& region,
                            const RunControl& control, FaultMotions* out, ProgressCounter* progress,
                            RecoveryWorkspace* workspace) {
  if (region.size() != table.status.size()) {
    return {StageStatus::kError, "recovery: the fault region does not match the lattice"};
  }
  for (std::size_t c = 0; c < region.size(); ++c) {
    if (region[c] && !table.inside(static_cast<CellId>(c))) {
      return {StageStatus::kError, "recovery: the fault region holds cell " + std::to_string(c) +
                                       ", which is not inside"};
    }
  }
  std::unique_ptr<RecoveryWorkspace> local;
  RecoveryWorkspace::Impl& ws = workspaceFor(table, workspace, &local);
  if (!ws.check.ok()) return ws.check;
  const SliceShape shape = sliceShape(table.lattice, {});
  if (StageResult r = recoverSlices(ws, region.data(), shape, control, progress, out); !r.ok()) {
    return r;
  }
  // docs/semantics.md 4 (revised): an inside cell outside FCT|w has L = 0, not "no value" (eq. 8
  // read literally would drop the fault from the minimum exactly where it hits).
  out->violated = 0;
  for (std::size_t c = 0; c < region.size(); ++c) {
    if (region[c] || !ws.inside[c]) continue;
    out->code[c] = kCodeViolated;
    ++out->violated;
  }
  return {};
}

namespace {
/// The per-cell form of what `compute` writes as kept (the tests' overloads below).
template <class Compute>
StageResult expanded(const CellTable& table, FaultRecovery* out, Compute compute) {
  FaultMotions kept;
  StageResult r = compute(&kept);
  if (r.ok()) *out = expandFault(table.lattice, kept);
  return r;
}
}  // namespace

StageResult recoverFrozen(const CellTable& table, std::span<const int> frozen,
                          const RunControl& control, FaultRecovery* out, ProgressCounter* progress,
                          RecoveryWorkspace* workspace) {
  return expanded(table, out, [&](FaultMotions* kept) {
    return recoverFrozen(table, frozen, control, kept, progress, workspace);
  });
}

StageResult recoverInRegion(const CellTable& table, const std::vector<uint8_t>& region,
                            const RunControl& control, FaultRecovery* out,
                            ProgressCounter* progress, RecoveryWorkspace* workspace) {
  return expanded(table, out, [&](FaultMotions* kept) {
    return recoverInRegion(table, region, control, kept, progress, workspace);
  });
}

uint64_t sliceCount(const Lattice& lattice, std::span<const int> frozen) {
  return sliceShape(lattice, frozen).count;
}

uint64_t recoveryScratchBytes(const Lattice& lattice, const std::vector<FaultSpec>& faults,
                              int threads) {
  // RecoveryWorkspace: forest, distances, border bits (uint32 each) and the inside mask.
  const uint64_t workspace = lattice.cellCount64() * (3 * sizeof(uint32_t) + 1);
  uint64_t peak = 0;
  for (const FaultSpec& f : faults) {
    const bool frozen = f.kind == FaultSpec::Kind::kFrozen;
    const SliceShape shape =
        sliceShape(lattice, frozen ? std::span<const int>(f.frozen) : std::span<const int>());
    const uint64_t workers =
        std::min<uint64_t>(static_cast<uint64_t>(std::max(threads, 1)), shape.count);
    const uint64_t region = frozen ? 0 : lattice.cellCount64();  // FCT|w mask
    peak = std::max(peak, region + workers * shape.size * 2 * sizeof(CellId));
  }
  return workspace + peak;
}

RecoveryEstimate estimateRecovery(const Lattice& lattice, const std::vector<FaultSpec>& faults,
                                  int threads, uint64_t engine_bytes) {
  RecoveryEstimate e;
  const uint64_t cells = lattice.cellCount64();
  // Per fault a code byte per cell (plus 20 bytes per target, not counted: a few per component);
  // per cell Lw and worst_fault.
  e.result_bytes = cells * (faults.size() + sizeof(double) + sizeof(int16_t));
  e.scratch_bytes = recoveryScratchBytes(lattice, faults, threads);
  for (const FaultSpec& f : faults) {
    if (f.kind != FaultSpec::Kind::kFrozen) {
      e.scratch_bytes += engine_bytes;
      break;
    }
  }
  return e;
}

void combineWorstCase(const Lattice& lattice, RecoveryResult* out, Longevity longevity) {
  const std::size_t n_cells = lattice.cellCount();
  out->Lw.assign(n_cells, kNaN);
  out->worst_fault.assign(n_cells, -1);
  for (std::size_t w = 0; w < out->faults.size(); ++w) {
    const bool guaranteed = longevity == Longevity::kGuaranteed;
    FaultMotions& f = out->faults[w];
    f.sum_L = f.sum_L_lo = 0;
    longevities(lattice, f, [&](CellId c, double L_paper, double L_lo) {
      if (!std::isnan(L_paper)) {  // in cell id order: results.json's means
        f.sum_L += L_paper;
        f.sum_L_lo += L_lo;
      }
      const double L = guaranteed ? L_lo : L_paper;
      // eq. 8: min over the faults applicable at c; strict < keeps the lowest index on ties.
      if (!std::isnan(L) && (out->worst_fault[c] < 0 || L < out->Lw[c])) {
        out->Lw[c] = L;
        out->worst_fault[c] = static_cast<int16_t>(w);
      }
    });
  }
}

}  // namespace lc::runtime
