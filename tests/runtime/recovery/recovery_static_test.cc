// Static faults through the containment engine (docs/semantics.md 4): FCT|w = the inside cells that
// are also inside the fault's formula, then recovery over FCT|w. Hand-built spec, no front end.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ir/units.h"
#include "runtime/recovery/recovery.h"
#include "tests/runtime/recovery_fixtures.h"
#include "tests/runtime/tape_builder.h"

namespace lc::runtime {
namespace {

/// Two joints over [-180, 180] at n_d = 12 (30 deg cells), task true everywhere, utility rising
/// with joint 1 (util = x1 / 11 by hand). Faults: frozen(2), and a forbidden band |q1| < 20 deg
/// (an obstacle the task did not model): literal 20deg - |q1| <= 0.
struct WallSpec {
  CompiledSpec spec;
  CellTable table;
};

WallSpec wallSpec(ContainmentMode mode) {
  WallSpec w;
  testing::TapeBuilder b(2);
  const uint32_t wall = b.op(Op::kSub, b.constant(20 * kDegToRad), b.op(Op::kAbs, b.var(0)));
  b.output(b.var(0), "util");
  b.output(wall, "wall");
  w.spec.name = "wall";
  w.spec.joints = {{"q1", 0, -kPi, kPi}, {"q2", 1, -kPi, kPi}};
  w.spec.tape = b.take();
  w.spec.grid.n_d = 12;
  w.spec.grid.containment = mode;
  w.spec.task.nodes = {Formula::Node{}};  // kTrue
  FaultSpec frozen{"frozen(2)", FaultSpec::Kind::kFrozen, {1}, {}, ""};
  FaultSpec band{"band", FaultSpec::Kind::kStatic, {}, {}, ""};
  Formula::Node lit;
  lit.kind = Formula::Kind::kLiteral;
  lit.output = 1;
  band.constraint.nodes = {lit};
  w.spec.faults = {frozen, band};
  w.table = testing::allInside(Lattice(w.spec.joints, 12, -kPi));
  std::vector<int32_t> x(2);
  for (CellId c = 0; c < w.table.lattice.cellCount(); ++c) {
    w.table.lattice.coords(c, x);
    w.table.util_hi[c] = w.table.util_lo[c] = x[0] / 11.0;
  }
  return w;
}

class StaticFault : public ::testing::TestWithParam<ContainmentMode> {};

TEST_P(StaticFault, ForbiddenBandSplitsTheRegion) {
  const WallSpec w = wallSpec(GetParam());
  RecoveryOptions options;
  options.containment.mode = GetParam();
  RunControl rc;
  rc.threads = 2;
  RecoveryResult r;
  ASSERT_TRUE(computeRecovery(w.spec, w.table, options, rc, &r).ok());
  const FaultRecovery band = expandFault(w.table.lattice, r.faults[1]);
  const FaultRecovery frozen2 = expandFault(w.table.lattice, r.faults[0]);
  // Columns x1 = 5, 6 ([-30, 0] and [0, 30] deg) meet the band: the fault violates the task at
  // once there (docs/semantics.md 4 revised: L = 0, not "no value"). Left of it x1 = 0..4 (best
  // cell x1 = 4), right of it x1 = 7..11 (best x1 = 11): two components.
  EXPECT_EQ(band.components, 2u);
  EXPECT_EQ(band.applicable, 10u * 12u);
  EXPECT_EQ(band.violated, 2u * 12u);
  std::vector<int32_t> x(2);
  for (CellId c = 0; c < w.table.lattice.cellCount(); ++c) {
    w.table.lattice.coords(c, x);
    if (x[0] == 5 || x[0] == 6) {
      EXPECT_EQ(band.next[c], kRecViolated) << c;
      EXPECT_EQ(band.L[c], 0.0);
      EXPECT_EQ(band.L_lo[c], 0.0);
      // The band is the worst case there: L_w = 0.
      EXPECT_EQ(r.worst_fault[c], 1);
      EXPECT_EQ(r.Lw[c], 0.0);
      continue;
    }
    EXPECT_DOUBLE_EQ(band.L[c], x[0] < 5 ? 4 / 11.0 : 1.0) << c;
    // frozen(2): the slice is the whole row, so L = 1 everywhere; the band is the worst case
    // left of the band and ties with frozen(2) on the right (lowest index wins).
    EXPECT_DOUBLE_EQ(frozen2.L[c], 1.0);
    EXPECT_EQ(r.worst_fault[c], x[0] < 5 ? 1 : 0) << c;
  }
}

TEST(StaticFault, GuaranteedLongevityTakesTheMinimumOfLlo) {
  WallSpec w = wallSpec(ContainmentMode::kFast);
  std::vector<int32_t> x(2);
  for (CellId c = 0; c < w.table.lattice.cellCount(); ++c) {  // util_lo a step below util_hi
    w.table.lattice.coords(c, x);
    w.table.util_lo[c] = x[0] / 11.0 - 0.05;
  }
  w.spec.longevity = Longevity::kGuaranteed;
  RecoveryOptions options;
  options.containment.mode = ContainmentMode::kFast;
  RunControl rc;
  RecoveryResult r;
  ASSERT_TRUE(computeRecovery(w.spec, w.table, options, rc, &r).ok());
  const FaultRecovery f0 = expandFault(w.table.lattice, r.faults[0]);
  const FaultRecovery f1 = expandFault(w.table.lattice, r.faults[1]);
  for (CellId c = 0; c < w.table.lattice.cellCount(); ++c) {
    const double want = std::min(f0.L_lo[c], f1.L_lo[c]);
    EXPECT_EQ(r.Lw[c], want) << c;
    // util_lo < util_hi at every target, so L_lo < L wherever the fault does not violate.
    if (r.Lw[c] > 0) {
      EXPECT_LT(r.Lw[c], std::min(f0.L[c], f1.L[c])) << c;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, StaticFault,
                         ::testing::Values(ContainmentMode::kFast, ContainmentMode::kCertified));

}  // namespace
}  // namespace lc::runtime
