#include "runtime/cells/decompose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "ir/text.h"
#include "ir/units.h"
#include "runtime/cells/containment.h"
#include "runtime/cells/util_bounds.h"
#include "runtime/exec/bytes.h"
#include "runtime/exec/parallel_chunks.h"

namespace lc::runtime {

namespace {

constexpr uint64_t kMaxCells = 0xfffffffeull;  // CellId kNoCell = 2^32 - 1 is reserved
constexpr uint64_t kChunkCells = 512;

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Per-chunk tallies (both passes use the same chunks), merged in chunk order after the pass
/// (sums, maxima, the lowest cell: the merged values do not depend on which thread or which
/// process did which chunk). A chunk's entry travels with its cells (encodeChunk).
struct ChunkStats {
  VerdictTally verdicts;
  std::vector<uint64_t> deciding;  ///< per task node (DecomposeStats::deciding_cells)
  uint64_t boxes = 0, failed_runs = 0;
  uint64_t util_undecided = 0, util_lo_from_bound = 0;
  double util_lo_gap = 0, util_hi_gap = 0;
  /// Lowest cell whose certificate contradicts the optimiser's values beyond the tolerance
  /// (kNoCell if none), and the message for it.
  CellId unsound_cell = kNoCell;
  std::string unsound;

  void put(ByteWriter* w) const {
    w->put<uint64_t>(verdicts.inside);
    w->put<uint64_t>(verdicts.outside);
    w->put<uint64_t>(verdicts.mixed);
    w->put<uint64_t>(verdicts.unknown);
    w->put<double>(verdicts.containment_gap);
    w->put<uint32_t>(static_cast<uint32_t>(deciding.size()));
    for (uint64_t v : deciding) w->put<uint64_t>(v);
    for (uint64_t v : {boxes, failed_runs, util_undecided, util_lo_from_bound}) w->put<uint64_t>(v);
    w->put<double>(util_lo_gap);
    w->put<double>(util_hi_gap);
    w->put<uint32_t>(unsound_cell);
    w->putString(unsound);
  }
  bool get(ByteReader* r) {
    verdicts.inside = r->get<uint64_t>();
    verdicts.outside = r->get<uint64_t>();
    verdicts.mixed = r->get<uint64_t>();
    verdicts.unknown = r->get<uint64_t>();
    verdicts.containment_gap = r->get<double>();
    if (r->get<uint32_t>() != deciding.size()) return false;
    for (uint64_t& v : deciding) v = r->get<uint64_t>();
    for (uint64_t* v : {&boxes, &failed_runs, &util_undecided, &util_lo_from_bound})
      *v = r->get<uint64_t>();
    util_lo_gap = r->get<double>();
    util_hi_gap = r->get<double>();
    unsound_cell = r->get<uint32_t>();
    unsound = r->getString(1 << 16);
    return r->ok();
  }
};

/// A chunk's result for the other processes and the checkpoint (runSharedChunks): its cells'
/// status; with_util (the utility pass) also util_lo, util_hi of its inside cells (the others
/// are NaN after that pass, and the classification pass has no utilities yet), then its
/// tallies. So a chunk costs 1 byte per cell + 16 per inside cell.
ChunkBytes encodeChunk(const CellTable& table, const ChunkStats& s, uint64_t begin, uint64_t end,
                       bool with_util) {
  ByteWriter w;
  const std::size_t n = static_cast<std::size_t>(end - begin);
  w.putBytes(table.status.data() + begin, n * sizeof(CellStatus));
  if (!table.deciding.empty() && !with_util) {
    for (uint64_t c = begin; c < end; ++c) w.put<uint16_t>(table.deciding[c]);
  }
  if (with_util) {
    for (uint64_t c = begin; c < end; ++c) {
      if (table.status[c] != CellStatus::kInside) continue;
      w.put<double>(table.util_lo[c]);
      w.put<double>(table.util_hi[c]);
    }
  }
  s.put(&w);
  return std::move(w.bytes());
}

/// Whether a chunk's verdict tally is its cells' statuses: a record whose checksum holds may
/// still be forged, and its counts must not reach the results. Pass 1 tallies the statuses; the
/// utility pass turned util_undecided of the inside cells unknown.
bool tallyMatches(const CellStatus* status, std::size_t n, const ChunkStats& s, bool with_util) {
  VerdictTally seen;
  for (std::size_t i = 0; i < n; ++i) seen.count(status[i]);
  const uint64_t moved = with_util ? s.util_undecided : 0;
  return moved <= s.verdicts.inside && moved <= seen.unknown &&
         seen.inside == s.verdicts.inside - moved && seen.outside == s.verdicts.outside &&
         seen.mixed == s.verdicts.mixed && seen.unknown - moved == s.verdicts.unknown;
}

bool decodeChunk(const ChunkBytes& bytes, uint64_t begin, uint64_t end, bool with_util,
                 CellTable* table, ChunkStats* s) {
  ByteReader r(bytes, 0);
  const std::size_t n = static_cast<std::size_t>(end - begin);
  const std::string_view status = r.getBytes(n * sizeof(CellStatus));
  if (!r.ok()) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = static_cast<uint8_t>(status[i]);
    if (!isCellStatus(v)) return false;
    table->status[begin + i] = static_cast<CellStatus>(v);
  }
  if (!table->deciding.empty() && !with_util) {
    for (std::size_t i = 0; i < n; ++i) table->deciding[begin + i] = r.get<uint16_t>();
  }
  for (std::size_t i = 0; i < n && with_util; ++i) {
    const bool inside = table->status[begin + i] == CellStatus::kInside;
    table->util_lo[begin + i] = inside ? r.get<double>() : kNaN;
    table->util_hi[begin + i] = inside ? r.get<double>() : kNaN;
  }
  return s->get(&r) && r.pos() == bytes.size() &&
         tallyMatches(table->status.data() + begin, n, *s, with_util);
}

/// The chunks of a pass over every cell of `table`. to_every_rank: the next pass reads its
/// results (the classification's statuses; the utility pass's when recovery runs on every
/// process, DecomposeOptions::table_to_every_rank).
PassShape cellPass(const char* name, const CellTable& table, bool to_every_rank) {
  return {name, table.lattice.cellCount64(), kChunkCells, to_every_rank};
}

std::string axisCounts(const Lattice& lattice) {
  std::string s;
  for (int j = 0; j < lattice.dims(); ++j) {
    if (j) s += " x ";
    s += std::to_string(lattice.axis(j).count);
  }
  return s;
}

auto codec(const CellTable* table, const std::vector<ChunkStats>* cs, bool with_util) {
  return [table, cs, with_util](uint64_t c, uint64_t begin, uint64_t end) {
    return encodeChunk(*table, (*cs)[c], begin, end, with_util);
  };
}
auto decoder(CellTable* table, std::vector<ChunkStats>* cs, bool with_util) {
  return [table, cs, with_util](uint64_t c, uint64_t begin, uint64_t end, const ChunkBytes& bytes) {
    return decodeChunk(bytes, begin, end, with_util, table, &(*cs)[c]);
  };
}

// Pass 1: a containment verdict for every cell.
StageResult classifyCells(const CompiledSpec& spec, const DecomposeOptions& options,
                          const RunControl& control, CellTable* table,
                          std::vector<ChunkStats>* cs) {
  const Lattice& lattice = table->lattice;
  const ContainmentOptions& copt = options.containment;
  const auto make_worker = [&](int) {
    return [&, engine = std::make_shared<ContainmentEngine>(spec, copt),
            box = std::vector<Interval>(lattice.dims())](uint64_t begin, uint64_t end) mutable {
      ChunkStats& s = (*cs)[begin / kChunkCells];
      for (uint64_t c = begin; c < end; ++c) {
        if (control.stopRequested()) return false;
        lattice.box(static_cast<CellId>(c), box);
        const ContainmentVerdict v = engine->classify(spec.task, box, &control);
        if (v.stopped) return false;
        table->status[c] = v.status;
        if (v.deciding < s.deciding.size()) {
          ++s.deciding[v.deciding];
          if (!table->deciding.empty()) table->deciding[c] = static_cast<uint16_t>(v.deciding);
        }
        s.boxes += static_cast<uint64_t>(v.boxes);
        s.failed_runs += static_cast<uint64_t>(v.failed_runs);
        s.verdicts.count(v.status);
        if (v.status == CellStatus::kUnknown && !v.violation_found) {
          s.verdicts.noteGap(v.phi_upper, v.phi_found);
        }
      }
      return true;
    };
  };
  return runSharedChunks(cellPass("decompose", *table, true), control, "decomposition", make_worker,
                         codec(table, cs, false), decoder(table, cs, false));
}

/// The utility bounder's settings for this decomposition.
UtilBoundsOptions utilOptions(const DecomposeOptions& options) {
  UtilBoundsOptions uopt;
  uopt.certify = options.certify_util;
  // Multi-start search for the util extremes (they can sit in several local optima of a cell):
  // certified mode takes enough starts and samples to find the sampled optimum in every cell
  // tried, fast mode a third of the cost for rare, tiny misses (docs/benchmarks.md).
  const bool fast = options.containment.mode == ContainmentMode::kFast;
  uopt.starts = fast ? 2 : 4;
  uopt.interior = fast ? 16 : 64;
  return uopt;
}

// Pass 2: util_lo / util_hi of every inside cell.
StageResult boundUtilities(const CompiledSpec& spec, const DecomposeOptions& options,
                           const RunControl& control, CellTable* table,
                           std::vector<ChunkStats>* cs) {
  const Lattice& lattice = table->lattice;
  const UtilBoundsOptions uopt = utilOptions(options);
  const auto make_worker = [&](int) {
    return [&, bounder = std::make_shared<UtilBounder>(spec.tape, spec.util_output, uopt),
            box = std::vector<Interval>(lattice.dims())](uint64_t begin, uint64_t end) mutable {
      ChunkStats& s = (*cs)[begin / kChunkCells];
      for (uint64_t c = begin; c < end; ++c) {
        if (table->status[c] != CellStatus::kInside) continue;
        if (control.stopRequested()) return false;
        lattice.box(static_cast<CellId>(c), box);
        const UtilBounds u = bounder->bound(box);
        s.failed_runs += static_cast<uint64_t>(u.failed_runs);
        if (!std::isfinite(u.lo) || !std::isfinite(u.hi)) {
          // No finite util found in a cell called inside (fast mode's evidence missed an
          // infeasible point, or every evaluation overflowed): its utility is undecided, so
          // the cell is too. It leaves the graph as unknown, counted (util_undecided).
          table->status[c] = CellStatus::kUnknown;
          ++s.util_undecided;  // moved from inside to unknown when the tallies are merged
          continue;
        }
        table->util_lo[c] = u.lo;
        table->util_hi[c] = u.hi;
        if (!options.certify_util) continue;  // fast: the optimiser's values, not proved
        double gap_lo = 0, gap_hi = 0;
        std::string why;
        if (!checkUtilCertificate(u, &gap_lo, &gap_hi, &why)) {
          if (c < s.unsound_cell) {
            s.unsound_cell = static_cast<CellId>(c);
            s.unsound = why;
          }
          continue;
        }
        // docs/semantics.md 3 (revised): certified util_lo is a proven lower bound of the cell's
        // minimum, so that L_lo is a guarantee: the optimiser's value where the certificate
        // puts it within goal_tol of the minimum, else the certified bound itself.
        if (!(gap_lo <= spec.goal_tol) && !std::isfinite(u.lo_bound)) {
          table->status[c] = CellStatus::kUnknown;  // no proven bound at all: undecided
          table->util_lo[c] = table->util_hi[c] = kNaN;
          ++s.util_undecided;
          continue;
        }
        s.util_lo_gap = std::max(s.util_lo_gap, gap_lo);
        s.util_hi_gap = std::max(s.util_hi_gap, gap_hi);
        if (gap_lo <= spec.goal_tol) continue;
        table->util_lo[c] = u.lo_bound;
        ++s.util_lo_from_bound;
      }
      return true;
    };
  };
  return runSharedChunks(cellPass("utility", *table, options.table_to_every_rank), control,
                         "decomposition", make_worker, codec(table, cs, true),
                         decoder(table, cs, true));
}

}  // namespace

bool DecomposeOptions::IsValid(std::string* error) const {
  if (!containment.IsValid(error)) {
    *error = "DecomposeOptions.containment." + error->substr(error->find('.') + 1);
    return false;
  }
  if (max_memory_bytes < 1) {
    *error = "DecomposeOptions.max_memory_bytes must be at least 1 (got 0)";
    return false;
  }
  return true;
}

StageResult checkGrid(const CompiledSpec& spec) {
  const GridSpec& g = spec.grid;
  if (!g.byJoint()) {
    if (g.n_d >= 1) return {};
    return {StageStatus::kError, "n_d must be at least 1 (got " + std::to_string(g.n_d) + ")"};
  }
  if (g.n_d_joints.size() != spec.joints.size()) {
    return {StageStatus::kError, g.ndText() + " gives " + std::to_string(g.n_d_joints.size()) +
                                     " values for " + std::to_string(spec.joints.size()) +
                                     " task joints"};
  }
  for (int n : g.n_d_joints) {
    if (n < 1) return {StageStatus::kError, "every n_d must be at least 1 (" + g.ndText() + ")"};
  }
  return {};
}

DecomposeEstimate estimateDecomposition(const CompiledSpec& spec, int threads) {
  DecomposeEstimate e;
  const Lattice lattice(spec.joints, spec.grid);
  uint64_t cells = 1;
  for (int j = 0; j < lattice.dims(); ++j) {
    if (__builtin_mul_overflow(cells, static_cast<uint64_t>(lattice.axis(j).count), &cells)) {
      e.cells_overflow = true;
      cells = UINT64_MAX;
      break;
    }
  }
  e.cells = cells;
  if (e.cells_overflow || __builtin_mul_overflow(cells, kCellTableBytesPerCell, &e.table_bytes)) {
    e.table_bytes = UINT64_MAX;
  }
  // Per thread: value, gradient and interval evaluators over at most two copies of the tape
  // (formula and util tapes), about 100 bytes per slot, plus optimiser and sample buffers.
  const uint64_t per_thread = 2 * 100 * static_cast<uint64_t>(spec.tape.n_slots) + (64u << 10);
  e.scratch_bytes = per_thread * static_cast<uint64_t>(std::max(threads, 1));
  return e;
}

namespace {

/// The lattice's cell count and the stage's memory against what cell ids and the budget allow.
StageResult checkSize(const CompiledSpec& spec, const DecomposeOptions& options,
                      const DecomposeEstimate& e, const Lattice& lattice) {
  const std::string n_d = spec.grid.ndText();
  if (e.cells_overflow || e.cells > kMaxCells) {
    return {StageStatus::kOutOfMemoryBudget,
            n_d + " gives " +
                (e.cells_overflow ? std::string("more than 2^64") : std::to_string(e.cells)) +
                " cells in the joint limits (" + axisCounts(lattice) + "), more than the " +
                std::to_string(kMaxCells) + " a cell id can address; lower n_d"};
  }
  // cells.csv's deciding literals: 2 more bytes per cell when kept.
  const uint64_t per_cell = kCellTableBytesPerCell + (options.keep_deciding ? 2 : 0);
  const uint64_t total = e.cells * per_cell + e.scratch_bytes;
  if (total > options.max_memory_bytes) {
    return {StageStatus::kOutOfMemoryBudget,
            "the decomposition at " + n_d + " needs about " + formatBytes(total) + " (" +
                std::to_string(e.cells) + " cells (" + axisCounts(lattice) + ") x " +
                std::to_string(per_cell) + " bytes for the cell table + " +
                formatBytes(e.scratch_bytes) +
                " of per-thread scratch), over the memory budget of " +
                formatBytes(options.max_memory_bytes) + "; lower n_d or raise --max-memory"};
  }
  return {};
}

/// An unsound certificate is a bug in an enclosure, never a property of the spec: the stage
/// fails, naming the lowest such cell (chunk order does not matter: lowest id).
StageResult checkCertificates(const std::vector<ChunkStats>& cs) {
  const ChunkStats* unsound = nullptr;
  for (const ChunkStats& s : cs) {
    if (s.unsound_cell != kNoCell && (!unsound || s.unsound_cell < unsound->unsound_cell))
      unsound = &s;
  }
  if (!unsound) return {};
  return {StageStatus::kError,
          "decomposition: utility certificate of cell " + std::to_string(unsound->unsound_cell) +
              " is unsound: " + unsound->unsound + " (an internal error; please report it)"};
}

/// The chunks' verdicts, counts and gaps merged into stats.
void tallyChunks(const std::vector<ChunkStats>& cs, const DecomposeOptions& options,
                 DecomposeStats* stats) {
  stats->deciding_cells.assign(cs.empty() ? 0 : cs.front().deciding.size(), 0);
  for (const ChunkStats& s : cs) {
    for (std::size_t n = 0; n < s.deciding.size(); ++n) stats->deciding_cells[n] += s.deciding[n];
  }
  stats->util_lo_gap = options.certify_util ? 0.0 : kNaN;
  stats->util_hi_gap = options.certify_util ? 0.0 : kNaN;
  VerdictTally verdicts;
  for (const ChunkStats& s : cs) {
    verdicts.merge(s.verdicts, options.containment.mode);
    stats->util_undecided += s.util_undecided;
    stats->util_lo_from_bound += s.util_lo_from_bound;
    stats->boxes += s.boxes;
    stats->failed_nlopt_runs += s.failed_runs;
    if (options.certify_util) {
      stats->util_lo_gap = std::max(stats->util_lo_gap, s.util_lo_gap);
      stats->util_hi_gap = std::max(stats->util_hi_gap, s.util_hi_gap);
    }
  }
  stats->inside = verdicts.inside - stats->util_undecided;  // pass 1 counted them inside
  stats->outside = verdicts.outside;
  stats->mixed = verdicts.mixed;
  stats->unknown = verdicts.unknown + stats->util_undecided;
  stats->containment_gap = verdicts.containment_gap;
}

}  // namespace

StageResult decompose(const CompiledSpec& spec, const DecomposeOptions& options,
                      const RunControl& control, CellTable* out, DecomposeStats* stats) {
  const auto t0 = Clock::now();
  *out = CellTable();
  *stats = DecomposeStats();
  std::string invalid;
  if (!options.IsValid(&invalid) || !utilOptions(options).IsValid(&invalid)) {
    return {StageStatus::kError, "decomposition: " + invalid};
  }
  if (StageResult bad = checkGrid(spec); !bad.ok()) return bad;
  stats->estimate = estimateDecomposition(spec, control.threads);
  const DecomposeEstimate& e = stats->estimate;
  const Lattice lattice(spec.joints, spec.grid);
  if (StageResult big = checkSize(spec, options, e, lattice); !big.ok()) return big;
  CellTable table;
  table.lattice = lattice;
  table.status.assign(e.cells, CellStatus::kOutside);
  table.util_lo.assign(e.cells, kNaN);
  table.util_hi.assign(e.cells, kNaN);
  // A node index is stored in 16 bits: a task of 65,535 nodes or more keeps the counts only.
  if (options.keep_deciding && spec.task.nodes.size() < kNoDeciding) {
    table.deciding.assign(e.cells, kNoDeciding);
  }
  std::vector<ChunkStats> cs(static_cast<std::size_t>(cellPass("", table, false).chunks()));
  for (ChunkStats& s : cs) s.deciding.assign(spec.task.nodes.size(), 0);

  const auto t1 = Clock::now();
  if (StageResult r = classifyCells(spec, options, control, &table, &cs); !r.ok()) return r;
  stats->seconds_classification = secondsSince(t1);
  const auto t2 = Clock::now();
  if (StageResult r = boundUtilities(spec, options, control, &table, &cs); !r.ok()) return r;
  stats->seconds_util = secondsSince(t2);

  if (StageResult r = checkCertificates(cs); !r.ok()) return r;
  stats->in_limits = e.cells;
  tallyChunks(cs, options, stats);
  const double table_bytes = static_cast<double>(table.status.capacity() * sizeof(CellStatus) +
                                                 table.util_lo.capacity() * sizeof(double) +
                                                 table.util_hi.capacity() * sizeof(double));
  stats->table_bytes_per_cell = e.cells ? table_bytes / static_cast<double>(e.cells) : 0.0;
  *out = std::move(table);
  stats->seconds_total = secondsSince(t0);
  return {};
}

}  // namespace lc::runtime
