#include "runtime/time/time_decompose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "ir/text.h"
#include "runtime/cells/containment.h"
#include "runtime/cells/util_bounds.h"
#include "runtime/exec/bytes.h"
#include "runtime/exec/parallel_chunks.h"

namespace lc::runtime {

namespace {

constexpr uint64_t kMaxQCells = 0xfffffffeull;  // CellId kNoCell is reserved
constexpr uint64_t kChunkQCells = 64;
using TimeUse = Formula::TimeUse;
using Kind = Formula::Kind;

/// A formula of one literal (the engine classifies literals one at a time).
Formula singleLiteral(const Formula::Node& lit) {
  Formula f;
  f.nodes.push_back(lit);
  f.root = 0;
  return f;
}

/// Per-literal plan of a formula, shared read-only by the threads.
struct Plan {
  const Formula& formula;
  std::vector<int> slot;           ///< per formula node: index into literals, -1 if not one
  std::vector<uint32_t> literals;  ///< literal node indices
  std::vector<Formula> single;     ///< per literal
  std::vector<int> progress_slot;  ///< per literal: index of its bounder, -1 unless progress

  explicit Plan(const Formula& f) : formula(f), slot(f.nodes.size(), -1) {
    int bounders = 0;
    for (uint32_t i = 0; i < f.nodes.size(); ++i) {
      if (f.nodes[i].kind != Kind::kLiteral) continue;
      slot[i] = static_cast<int>(literals.size());
      literals.push_back(i);
      single.push_back(singleLiteral(f.nodes[i]));
      progress_slot.push_back(f.nodes[i].time == TimeUse::kProgress ? bounders++ : -1);
    }
  }
};

/// A literal's or a subformula's verdict over (c, k) while the formula is combined:
/// kViolated, a point of the box fails it (so it is not inside) but nothing proved it fails
/// on the whole box.
enum class Part : uint8_t { kInside, kOutside, kViolated, kUnknown };

Part partOf(const ContainmentVerdict& v) {
  switch (v.status) {
    case CellStatus::kInside:
      return Part::kInside;
    case CellStatus::kOutside:
      return Part::kOutside;
    case CellStatus::kMixed:
      return Part::kViolated;
    case CellStatus::kUnknown:
      return v.violation_found ? Part::kViolated : Part::kUnknown;
  }
  return Part::kUnknown;
}

struct alignas(64) ThreadTally {
  VerdictTally verdicts;  ///< per space-time cell; the gap of whole-formula unknowns
  uint64_t literal = 0, varying = 0, whole = 0;
  uint64_t range = 0;  ///< interval bounds of a varying literal over a range of slices
};

/// One thread's engines and the verdicts of the q-cell in hand.
class CellClassifier {
 public:
  /// `control` is passed to the containment engine so a slow cell's bisection stops when
  /// asked to (its verdict is then meaningless; the caller abandons the stage).
  CellClassifier(const CompiledSpec& spec, const Plan& plan, const TimeTable& shape,
                 const DecomposeOptions& options, const RunControl* control, bool settle)
      : spec_(spec),
        plan_(plan),
        fast_(options.containment.mode == ContainmentMode::kFast),
        settle_(settle),
        engine_(spec, options.containment),
        control_(control),
        n_(static_cast<int>(spec.joints.size())),
        box_(n_ + 1),
        fixed_(plan.literals.size()),
        max_h0_(plan.literals.size()),
        max_h0_bound_(plan.literals.size()),
        offsets_(plan.literals.size()),
        varying_(plan.literals.size()),
        varying_slice_(plan.literals.size(), -1),
        n_t_(spec.time.n_t),
        range_stamp_(plan.literals.size()),
        range_proved_(plan.literals.size()) {
    // Nodes of the binary tree over the slices (heap order, root 1): fewer than 4 * n_t.
    for (std::size_t l = 0; l < plan.literals.size(); ++l) {
      if (plan.formula.nodes[plan.literals[l]].time != TimeUse::kVarying) continue;
      range_stamp_[l].assign(4 * static_cast<std::size_t>(std::max(n_t_, 1)), 0);
      range_proved_[l].assign(4 * static_cast<std::size_t>(std::max(n_t_, 1)), 0);
    }
    UtilBoundsOptions u;
    u.certify = !fast_;
    u.starts = fast_ ? 2 : 4;
    u.interior = fast_ ? 16 : 64;
    for (std::size_t l = 0; l < plan.literals.size(); ++l) {
      if (plan.progress_slot[l] < 0) continue;
      // literal() asks max_h0_bound + a*t_hi <= 0 of each slice: the bound is computed as far
      // as those answers need (UtilBounder::boundMax).
      const double slope = plan.formula.nodes[plan.literals[l]].slope;
      for (int k = 0; k < shape.n_t; ++k) offsets_[l].push_back(slope * shape.tHi(k));
      bounders_.push_back(
          std::make_unique<UtilBounder>(spec.tape, plan.formula.nodes[plan.literals[l]].output, u));
    }
  }

  /// Decides the per-q-cell literals of c (those without t, and the progress bounds).
  void beginCell(const Lattice& lattice, CellId c, ThreadTally* tally) {
    lattice.box(c, std::span<Interval>(box_.data(), n_));
    std::fill(varying_slice_.begin(), varying_slice_.end(), -1);
    ++generation_;  // forgets the range proofs of the previous q-cell
    for (std::size_t l = 0; l < plan_.literals.size(); ++l) {
      const Formula::Node& lit = plan_.formula.nodes[plan_.literals[l]];
      if (lit.time == TimeUse::kNone) {
        box_[n_] = Interval{0, spec_.horizon};
        fixed_[l] = partOf(engine_.classifyInside(plan_.single[l], box_, control_));
        ++tally->literal;
      } else if (lit.time == TimeUse::kProgress) {
        box_[n_] = Interval{0, 0};  // h(q, 0): the literal is a*t + h(q, 0)
        const UtilBounds b = bounders_[plan_.progress_slot[l]]->boundMax(box_, offsets_[l]);
        max_h0_[l] = b.hi;
        max_h0_bound_[l] = fast_ ? b.hi : b.hi_bound;
        ++tally->literal;
      }
    }
  }

  /// Verdict of (c, k), t in [t_lo, t_hi]. Without `settle` (a static fault's FCT|w, read
  /// only for inside) a box known not to be inside is kUnknown.
  CellStatus classify(int k, double t_lo, double t_hi, ThreadTally* tally) {
    k_ = k;
    t_lo_ = t_lo;
    t_hi_ = t_hi;
    tally_ = tally;
    const Part s = node(plan_.formula.root);
    box_[n_] = Interval{t_lo, t_hi};
    switch (s) {
      case Part::kInside:
        return CellStatus::kInside;
      case Part::kOutside:
        return CellStatus::kOutside;
      case Part::kViolated:
        return settle_ ? engine_.settleNotInside(plan_.formula, box_) : CellStatus::kUnknown;
      case Part::kUnknown:
        break;
    }
    const ContainmentVerdict v = settle_ ? engine_.classify(plan_.formula, box_, control_)
                                         : engine_.classifyInside(plan_.formula, box_, control_);
    ++tally->whole;
    if (v.status == CellStatus::kUnknown && !v.violation_found) {
      tally->verdicts.noteGap(v.phi_upper, v.phi_found);
    }
    return v.status;
  }

 private:
  Part literal(uint32_t i) {
    const int l = plan_.slot[i];
    const Formula::Node& lit = plan_.formula.nodes[i];
    switch (lit.time) {
      case TimeUse::kNone:
        return fixed_[l];
      case TimeUse::kProgress: {
        // Increasing in t: it holds on the slice iff it holds at t_hi (docs/semantics.md 9).
        const double a_t = lit.slope * t_hi_;
        if (max_h0_[l] + a_t > 0) return Part::kViolated;  // a point of the box fails
        if (max_h0_bound_[l] + a_t <= 0) return Part::kInside;
        return Part::kUnknown;
      }
      case TimeUse::kVarying:
        if (varying_slice_[l] != k_) {
          varying_slice_[l] = k_;
          if (insideOverARange(l)) {
            varying_[l] = Part::kInside;
          } else {
            box_[n_] = Interval{t_lo_, t_hi_};
            varying_[l] = partOf(engine_.classifyInside(plan_.single[l], box_, control_));
            ++tally_->literal;
            ++tally_->varying;
          }
        }
        return varying_[l];
    }
    return Part::kUnknown;
  }

  /// Whether one interval bound proves varying literal l over a range of slices holding k_:
  /// the ranges of a binary tree over [0, n_t) (the root is the whole horizon, a node's
  /// children its halves) from the root down to k_'s parent, each tested once per q-cell
  /// (cached under the cell's generation). A literal far from where it fails (a cell the
  /// moving obstacle never comes near) is then proved for every slice by one bound; the
  /// verdicts are those of the slice-by-slice classification or better (inside over a range is
  /// inside over each slice of it).
  bool insideOverARange(int l) {
    const int n_t = n_t_;
    int node = 1, a = 0, b = n_t;
    std::vector<uint32_t>& stamp = range_stamp_[l];
    std::vector<uint8_t>& proved = range_proved_[l];
    while (b - a > 1) {
      if (stamp[node] != generation_) {
        stamp[node] = generation_;
        box_[n_] = Interval{a * spec_.horizon / n_t, b * spec_.horizon / n_t};
        proved[node] = engine_.insideByOneBound(plan_.single[l], box_) ? 1 : 0;
        ++tally_->range;
      }
      if (proved[node]) return true;
      const int m = a + (b - a) / 2;
      if (k_ < m) {
        node = 2 * node;
        b = m;
      } else {
        node = 2 * node + 1;
        a = m;
      }
    }
    return false;
  }

  // The combination (sound both ways: a point failing a conjunct fails the and, a conjunct
  // failing on the whole box makes the and fail there; a disjunct holding on the whole box
  // makes the or hold there). The first conjunct that fails ends the and, as it settles
  // "not inside"; the whole formula's bound then tells outside (settleNotInside).
  Part node(uint32_t i) {
    const Formula::Node& n = plan_.formula.nodes[i];
    switch (n.kind) {
      case Kind::kTrue:
        return Part::kInside;
      case Kind::kFalse:
        return Part::kOutside;
      case Kind::kLiteral:
        return literal(i);
      case Kind::kAnd: {
        bool all_inside = true;
        for (uint32_t c : n.children) {
          const Part s = node(c);
          if (s == Part::kOutside || s == Part::kViolated) return s;
          all_inside = all_inside && s == Part::kInside;
        }
        return all_inside ? Part::kInside : Part::kUnknown;
      }
      case Kind::kOr:
        for (uint32_t c : n.children) {
          if (node(c) == Part::kInside) return Part::kInside;
        }
        return Part::kUnknown;
    }
    return Part::kUnknown;
  }

  const CompiledSpec& spec_;
  const Plan& plan_;
  bool fast_;
  bool settle_;
  ContainmentEngine engine_;
  const RunControl* control_;
  int n_;
  std::vector<Interval> box_;  ///< the q-cell's box and, last, the time interval
  std::vector<std::unique_ptr<UtilBounder>> bounders_;
  std::vector<Part> fixed_;
  std::vector<double> max_h0_, max_h0_bound_;
  std::vector<std::vector<double>> offsets_;  ///< per progress literal: a*t_hi of each slice
  std::vector<Part> varying_;
  std::vector<int> varying_slice_;
  int n_t_;
  std::vector<std::vector<uint32_t>> range_stamp_;  ///< per varying literal, per tree node
  std::vector<std::vector<uint8_t>> range_proved_;
  uint32_t generation_ = 0;  ///< q-cells begun (0: none)
  int k_ = 0;
  double t_lo_ = 0, t_hi_ = 0;
  ThreadTally* tally_ = nullptr;
};

/// A chunk of q-cells' result for the other processes and the checkpoint (runSharedChunks):
/// their verdicts in every slice, then the chunk's tally.
ChunkBytes encodeChunk(const TimeTable& shape, const std::vector<CellStatus>& status,
                       const ThreadTally& t, uint64_t begin, uint64_t end) {
  ByteWriter w;
  for (int k = 0; k < shape.n_t; ++k) {
    w.putBytes(status.data() + shape.id(static_cast<CellId>(begin), k),
               (end - begin) * sizeof(CellStatus));
  }
  for (uint64_t v : {t.verdicts.inside, t.verdicts.outside, t.verdicts.mixed, t.verdicts.unknown,
                     t.literal, t.varying, t.whole, t.range}) {
    w.put<uint64_t>(v);
  }
  w.put<double>(t.verdicts.containment_gap);
  return std::move(w.bytes());
}

bool decodeChunk(const ChunkBytes& bytes, const TimeTable& shape, uint64_t begin, uint64_t end,
                 std::vector<CellStatus>* status, ThreadTally* t) {
  ByteReader r(bytes, 0);
  for (int k = 0; k < shape.n_t; ++k) {
    const std::string_view v = r.getBytes((end - begin) * sizeof(CellStatus));
    if (!r.ok()) return false;
    for (char ch : v) {
      if (!isCellStatus(static_cast<uint8_t>(ch))) return false;
    }
    std::memcpy(status->data() + shape.id(static_cast<CellId>(begin), k), v.data(), v.size());
  }
  for (uint64_t* v : {&t->verdicts.inside, &t->verdicts.outside, &t->verdicts.mixed,
                      &t->verdicts.unknown, &t->literal, &t->varying, &t->whole, &t->range}) {
    *v = r.get<uint64_t>();
  }
  t->verdicts.containment_gap = r.get<double>();
  if (!r.ok() || r.pos() != bytes.size()) return false;
  // A record whose checksum holds may still be forged: its tally must be its verdicts (the
  // cells outside the mask are kOutside, not counted).
  VerdictTally seen;
  for (int k = 0; k < shape.n_t; ++k) {
    for (uint64_t c = begin; c < end; ++c) {
      seen.count((*status)[shape.id(static_cast<CellId>(c), k)]);
    }
  }
  return seen.inside == t->verdicts.inside && seen.unknown == t->verdicts.unknown &&
         seen.mixed == t->verdicts.mixed && t->verdicts.outside <= seen.outside;
}

/// Classifies `formula` on the space-time cells where mask (if given) is inside; the others
/// get kOutside. Tallies are kept per chunk of q-cells (merged in chunk order by the caller).
StageResult classifyAll(const CompiledSpec& spec, const Formula& formula, const TimeTable& shape,
                        const std::vector<CellStatus>* mask, const DecomposeOptions& options,
                        const RunControl& control, const char* stage, std::vector<CellStatus>* out,
                        std::vector<ThreadTally>* tallies) {
  const Plan plan(formula);
  // The other ranks stop after this pass (src/pipeline/job.h): its results go to the root only.
  const PassShape pass{stage, shape.qCells(), kChunkQCells, /*to_every_rank=*/false};
  out->assign(shape.size(), CellStatus::kOutside);
  tallies->assign(static_cast<std::size_t>(pass.chunks()), ThreadTally{});
  const auto make_worker = [&](int) {
    return [&, cc = std::make_shared<CellClassifier>(spec, plan, shape, options, &control,
                                                     /*settle=*/mask == nullptr)](uint64_t begin,
                                                                                  uint64_t end) {
      ThreadTally& tally = (*tallies)[begin / kChunkQCells];
      for (uint64_t c = begin; c < end; ++c) {
        if (control.stopRequested()) return false;
        bool any = mask == nullptr;
        for (int k = 0; k < shape.n_t && !any; ++k) {
          any = (*mask)[shape.id(static_cast<CellId>(c), k)] == CellStatus::kInside;
        }
        if (!any) continue;
        cc->beginCell(shape.lattice, static_cast<CellId>(c), &tally);
        for (int k = 0; k < shape.n_t; ++k) {
          const StId id = shape.id(static_cast<CellId>(c), k);
          if (mask && (*mask)[id] != CellStatus::kInside) continue;
          const CellStatus s = cc->classify(k, shape.tLo(k), shape.tHi(k), &tally);
          (*out)[id] = s;
          tally.verdicts.count(s);
        }
      }
      return true;
    };
  };
  return runSharedChunks(
      pass, control, "time-extended decomposition", make_worker,
      [&](uint64_t c, uint64_t begin, uint64_t end) {
        return encodeChunk(shape, *out, (*tallies)[c], begin, end);
      },
      [&](uint64_t c, uint64_t begin, uint64_t end, const ChunkBytes& bytes) {
        return decodeChunk(bytes, shape, begin, end, out, &(*tallies)[c]);
      });
}

/// A classification that did not finish: a stop in this stage's words, else its error.
StageResult stoppedOr(const StageResult& r) {
  if (r.status != StageStatus::kCancelled && r.status != StageStatus::kTimeLimit) return r;
  return {r.status, std::string("time-extended decomposition") +
                        (r.status == StageStatus::kCancelled ? " interrupted"
                                                             : " stopped by the time limit")};
}

}  // namespace

uint64_t spaceTimeCells(const CompiledSpec& spec, bool* overflow) {
  const DecomposeEstimate e = estimateDecomposition(spec, 1);
  uint64_t cells = 0;
  *overflow =
      e.cells_overflow ||
      __builtin_mul_overflow(e.cells, static_cast<uint64_t>(std::max(spec.time.n_t, 0)), &cells);
  return *overflow ? UINT64_MAX : cells;
}

uint64_t estimateTimeBytes(const CompiledSpec& spec, uint64_t space_time_cells) {
  // status 1; U and every fault: last slice (2) + next hop (1); L_w (2) + worst fault (2);
  // one region mask (1) while a static fault is classified; a spec's own perf (8; the default
  // perf = L_w is not stored, time_paths.h); the FT path's dynamic programme (time_paths.cc:
  // every slice's reachable cells (4) and choices (1) until the path is read, and the sorted
  // perf lists of two adjacent slices, at most 2 x 8 bytes per space-time cell); the stored
  // recovery file built in memory when writing (status + U + one code per fault, time_store.h).
  const uint64_t per_cell = 1 + 3 * (1 + spec.faults.size()) + 4 + 1 +
                            (spec.perf.is_default ? 0 : 8) + (4 + 1 + 16) +
                            (2 + spec.faults.size());
  uint64_t bytes = 0;
  if (__builtin_mul_overflow(space_time_cells, per_cell, &bytes)) return UINT64_MAX;
  return bytes;
}

StageResult checkTimeBudget(const CompiledSpec& spec, uint64_t max_memory_bytes, int threads) {
  if (StageResult bad = checkGrid(spec); !bad.ok()) return bad;
  const DecomposeEstimate e = estimateDecomposition(spec, threads);
  bool overflow = false;
  const uint64_t cells = spaceTimeCells(spec, &overflow);
  const std::string grid = spec.grid.ndText() + ", n_t = " + std::to_string(spec.time.n_t);
  if (e.cells_overflow || e.cells > kMaxQCells || overflow) {
    return {StageStatus::kOutOfMemoryBudget,
            grid + " gives more space-time cells than lcrun can address (" +
                (overflow ? std::string("over 2^64") : std::to_string(cells)) +
                "); lower n_d or n_t"};
  }
  const uint64_t bytes = estimateTimeBytes(spec, cells);
  const uint64_t total = bytes == UINT64_MAX ? bytes : bytes + e.scratch_bytes;
  if (total > max_memory_bytes) {
    return {StageStatus::kOutOfMemoryBudget,
            "the time-extended run at " + grid + " needs about " + formatBytes(total) + " (" +
                std::to_string(e.cells) + " q-cells x " + std::to_string(spec.time.n_t) +
                " slices = " + std::to_string(cells) +
                " space-time cells), over the memory "
                "budget of " +
                formatBytes(max_memory_bytes) + "; lower n_d or n_t or raise --max-memory"};
  }
  return {};
}

StageResult decomposeTime(const CompiledSpec& spec, const DecomposeOptions& options,
                          const RunControl& control, TimeTable* out, TimeDecomposeStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  *out = TimeTable();
  *stats = TimeDecomposeStats();
  if (!spec.time.extended || spec.time.n_t < 1) {
    return {StageStatus::kError, "the spec is not time-extended (n_t unset)"};
  }
  if (spec.tape.n_vars != spec.joints.size() + 1) {
    return {StageStatus::kError, "a time-extended tape has the joints and t as variables"};
  }
  if (StageResult r = checkTimeBudget(spec, options.max_memory_bytes, control.threads); !r.ok()) {
    return r;
  }
  TimeTable table;
  table.lattice = Lattice(spec.joints, spec.grid);
  table.n_t = spec.time.n_t;
  table.horizon = spec.horizon;
  std::vector<ThreadTally> tallies;
  if (StageResult r = classifyAll(spec, spec.task, table, nullptr, options, control, "decompose",
                                  &table.status, &tallies);
      !r.ok()) {
    return stoppedOr(r);
  }
  stats->q_cells = table.qCells();
  stats->cells = table.size();
  VerdictTally verdicts;
  for (const ThreadTally& t : tallies) {
    verdicts.merge(t.verdicts, options.containment.mode);
    stats->literal_decisions += t.literal;
    stats->varying_decisions += t.varying;
    stats->varying_range_bounds += t.range;
    stats->whole_formula_calls += t.whole;
  }
  stats->inside = verdicts.inside;
  stats->outside = verdicts.outside;
  stats->mixed = verdicts.mixed;
  stats->unknown = verdicts.unknown;
  stats->containment_gap = verdicts.containment_gap;
  // Cells never classified (no mask here, so none) count as outside in the table.
  stats->outside += table.size() - stats->inside - stats->outside - stats->mixed - stats->unknown;
  stats->inside_per_slice.assign(table.n_t, 0);
  for (int k = 0; k < table.n_t; ++k) {
    for (CellId c = 0; c < table.qCells(); ++c) stats->inside_per_slice[k] += table.inside(c, k);
  }
  *out = std::move(table);
  stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {};
}

StageResult classifyFaultRegion(const CompiledSpec& spec, const Formula& constraint,
                                const TimeTable& table, const DecomposeOptions& options,
                                const RunControl& control, std::vector<uint8_t>* region) {
  std::vector<CellStatus> status;
  std::vector<ThreadTally> tallies;
  RunControl quiet = control;
  quiet.progress = nullptr;
  if (StageResult r = classifyAll(spec, constraint, table, &table.status, options, quiet,
                                  "recovery", &status, &tallies);
      !r.ok()) {
    return stoppedOr(r);
  }
  region->assign(status.size(), 0);
  for (std::size_t i = 0; i < status.size(); ++i) {
    (*region)[i] = status[i] == CellStatus::kInside && table.status[i] == CellStatus::kInside;
  }
  return {};
}

}  // namespace lc::runtime
