// The time-extended stages on compiled specs (docs/semantics.md 9):
//  - consistency with the time-free run (a progress-only task run time-extended by setting
//    n_t): (c, k) inside iff c inside and util_lo(c) >= t_hi(k), up to unknown cells, and
//    L((c, 0), w) <= L(c, w);
//  - sampling soundness: every sampled (q, t) of an inside space-time cell satisfies the task.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/cells/decompose.h"
#include "runtime/eval/tape_eval.h"
#include "runtime/recovery/recovery.h"
#include "runtime/time/time_decompose.h"
#include "runtime/time/time_recovery.h"

namespace lc::runtime {
namespace {

lang::CompileResult compileSpec(const std::string& name, std::vector<std::string> sets) {
  lang::CompileOptions options;
  for (std::string& s : sets) options.overrides.push_back({std::move(s)});
  return lang::compileSpecFile(std::string(LC_SOURCE_DIR) + "/specs/" + name, options);
}

/// docs/semantics.md 9's consistency property on `spec` at n_d, run time-extended with n_t
/// slices: compared at no fewer than `min_compared` (c, k).
void expectConsistentWithTheTimeFreeRun(const std::string& spec, int n_d, int n_t,
                                        int min_compared) {
  const std::string nd = "n_d=" + std::to_string(n_d);
  const lang::CompileResult free_run = compileSpec(spec, {nd});
  const lang::CompileResult timed = compileSpec(spec, {nd, "n_t=" + std::to_string(n_t)});
  ASSERT_TRUE(free_run.ok() && timed.ok()) << spec;
  ASSERT_FALSE(free_run.spec.time.extended);
  ASSERT_TRUE(timed.spec.time.extended);
  RunControl control;
  control.threads = 2;
  DecomposeOptions options;
  // The time-free util_lo compared here is the optimiser's value (a point's utility, >= the
  // cell's minimum), as the progress literals' verdicts are decided from the optimiser's
  // maximum of h(q, 0) and its certified bound; the certified util_lo (a proven lower bound,
  // docs/semantics.md 3) may sit below a slice end where the space-time cell is proved inside.
  DecomposeOptions free_options;
  free_options.certify_util = false;
  CellTable cells;
  DecomposeStats stats;
  ASSERT_TRUE(decompose(free_run.spec, free_options, control, &cells, &stats).ok());
  RecoveryResult rec;
  ASSERT_TRUE(computeRecovery(free_run.spec, cells, RecoveryOptions{}, control, &rec).ok());
  TimeTable table;
  TimeDecomposeStats tstats;
  ASSERT_TRUE(decomposeTime(timed.spec, options, control, &table, &tstats).ok());
  TimeRecoveryResult trec;
  ASSERT_TRUE(computeTimeRecovery(timed.spec, table, options, control, &trec).ok());
  ASSERT_EQ(table.qCells(), cells.status.size());
  int compared = 0;
  for (CellId c = 0; c < table.qCells(); ++c) {
    for (int k = 0; k < table.n_t; ++k) {
      const CellStatus s = table.status[table.id(c, k)];
      if (s == CellStatus::kUnknown || cells.status[c] == CellStatus::kUnknown) continue;
      const bool expected = cells.inside(c) && cells.util_lo[c] >= table.tHi(k);
      // util_lo within the certificate's gap of a slice end may go either way.
      if (cells.inside(c) && std::abs(cells.util_lo[c] - table.tHi(k)) < 1e-6) continue;
      EXPECT_EQ(s == CellStatus::kInside, expected) << "cell " << c << " slice " << k;
      ++compared;
    }
    if (!table.inside(c, 0)) continue;
    for (std::size_t w = 0; w < timed.spec.faults.size(); ++w) {
      const double L_timed = sliceEnd(table, trec.faults[w].rec.last[table.id(c, 0)]);
      double L = 0, L_lo = 0;
      rec.faults[w].longevity(cells.lattice, c, &L, &L_lo);
      EXPECT_LE(L_timed, L + 1e-9) << "cell " << c << " fault " << w;
    }
  }
  EXPECT_GT(compared, min_compared);
}

TEST(TimeConsistency, ProgressOnlySpecMatchesTheTimeFreeRun) {
  expectConsistentWithTheTimeFreeRun("planar3r_reach.lc", 8, 6, 1000);
}

// The Puma reachable task (prox >= t only) at 45 deg cells, 4 slices.
TEST(TimeConsistency, PumaReachableMatchesTheTimeFreeRun) {
  expectConsistentWithTheTimeFreeRun("puma560_reachable.lc", 8, 4, 2000);
}

TEST(TimeSoundness, SampledPointsOfInsideCellsSatisfyTheTask) {
  const lang::CompileResult r = compileSpec("puma560_moving_obstacle.lc", {"n_d=6", "n_t=4"});
  ASSERT_TRUE(r.ok());
  const CompiledSpec& spec = r.spec;
  RunControl control;
  control.threads = 2;
  TimeTable table;
  TimeDecomposeStats stats;
  ASSERT_TRUE(decomposeTime(spec, DecomposeOptions{}, control, &table, &stats).ok());
  ASSERT_GT(stats.inside, 0u);
  ValueEvaluator eval(spec.tape);
  std::vector<double> x(spec.joints.size() + 1), out(spec.tape.outputs.size());
  std::vector<Interval> box(spec.joints.size());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  uint64_t samples = 0;
  for (StId s = 0; s < table.size(); ++s) {
    if (table.status[s] != CellStatus::kInside) continue;
    table.lattice.box(table.cellOf(s), box);
    const int k = table.sliceOf(s);
    for (int i = 0; i < 20; ++i) {
      for (std::size_t j = 0; j < box.size(); ++j) x[j] = box[j].lo + u(rng) * box[j].width();
      x.back() = table.tLo(k) + u(rng) * (table.tHi(k) - table.tLo(k));
      eval.eval(x, out);
      ASSERT_LE(out[spec.phi_output], 0) << "space-time cell " << s;
      ++samples;
    }
  }
  EXPECT_GT(samples, 100u);
}

// The four verdicts over space-time cells (docs/semantics.md 3, 9): no sampled (q, t) of an
// outside cell satisfies the task; a mixed cell is never inside or outside by the samples
// (some sample of most mixed cells fails, every one of the cells found both ways is mixed or
// unknown).
TEST(TimeSoundness, OutsideCellsHaveNoSatisfyingSampleAndMixedCellsBoth) {
  const lang::CompileResult r = compileSpec("puma560_moving_obstacle.lc", {"n_d=6", "n_t=4"});
  ASSERT_TRUE(r.ok());
  const CompiledSpec& spec = r.spec;
  RunControl control;
  TimeTable table;
  TimeDecomposeStats stats;
  ASSERT_TRUE(decomposeTime(spec, DecomposeOptions{}, control, &table, &stats).ok());
  ASSERT_GT(stats.outside, 0u);
  ASSERT_GT(stats.mixed, 0u);
  EXPECT_EQ(stats.inside + stats.outside + stats.mixed + stats.unknown, table.size());
  ValueEvaluator eval(spec.tape);
  std::vector<double> x(spec.joints.size() + 1), out(spec.tape.outputs.size());
  std::vector<Interval> box(spec.joints.size());
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  uint64_t mixed_both = 0;
  for (StId s = 0; s < table.size(); ++s) {
    const CellStatus st = table.status[s];
    table.lattice.box(table.cellOf(s), box);
    const int k = table.sliceOf(s);
    bool holds = false, fails = false;
    for (int i = 0; i < 40; ++i) {
      for (std::size_t j = 0; j < box.size(); ++j) x[j] = box[j].lo + u(rng) * box[j].width();
      x.back() = table.tLo(k) + u(rng) * (table.tHi(k) - table.tLo(k));
      eval.eval(x, out);
      holds = holds || out[spec.phi_output] <= 0;
      fails = fails || out[spec.phi_output] > 0;
    }
    if (st == CellStatus::kOutside) EXPECT_FALSE(holds) << "space-time cell " << s;
    if (holds && fails) {
      EXPECT_TRUE(st == CellStatus::kMixed || st == CellStatus::kUnknown) << "cell " << s;
    }
    mixed_both += st == CellStatus::kMixed && holds && fails;
  }
  EXPECT_GT(mixed_both, stats.mixed / 2);
}

}  // namespace
}  // namespace lc::runtime
