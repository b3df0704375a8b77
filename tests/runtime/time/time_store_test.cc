// The stored recovery motions of a time-extended run (format version 6): round trip against
// the in-memory recursions on random grids, paths by next hops, slices of a time, and refusal
// of damaged, truncated, foreign and time-free files.
#include "runtime/time/time_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "runtime/recovery/recovery_store.h"
#include "runtime/recovery/store_format.h"
#include "tests/runtime/store_versions.h"

namespace lc::runtime {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Fixture {
  CompiledSpec spec;
  TimeTable table;
  TimeRecoveryResult rec;
};

/// A random 3-joint grid of 4-6 cells per joint, 5 slices, ~75 % inside, some unknown; faults
/// frozen(2), frozen(1,3) and a static one whose region drops every seventh inside cell. The
/// lattice has n_d = 6, or n_d[j] cells per turn on joint j when `n_d` is given.
Fixture makeFixture(uint32_t seed, const std::vector<int>& n_d = {}) {
  std::mt19937 rng(seed);
  Fixture f;
  std::vector<JointSpec> joints;
  const std::vector<int> per_joint = n_d.empty() ? std::vector<int>(3, 6) : n_d;
  for (int j = 0; j < 3; ++j) {
    const int cells = std::uniform_int_distribution<int>(4, 6)(rng);
    joints.push_back({"q", j, -kPi, -kPi + cells * 2 * kPi / per_joint[j]});
  }
  f.table.lattice = Lattice(joints, per_joint, -kPi);
  f.table.n_t = 5;
  f.table.horizon = 1.0;
  std::uniform_int_distribution<int> pick(0, 99);
  f.table.status.resize(f.table.size());
  for (auto& s : f.table.status) {
    const int v = pick(rng);
    s = v < 75 ? CellStatus::kInside : v < 90 ? CellStatus::kOutside : CellStatus::kUnknown;
  }
  f.spec.hash = 0x1234abcd5678ef90ull;
  f.spec.grid.n_d = n_d.empty() ? 6 : 0;
  f.spec.grid.n_d_joints = n_d;
  f.spec.grid.origin = -kPi;
  f.spec.faults = {{"frozen(2)", FaultSpec::Kind::kFrozen, {1}, {}, ""},
                   {"frozen(1,3)", FaultSpec::Kind::kFrozen, {0, 2}, {}, ""},
                   {"shelf", FaultSpec::Kind::kStatic, {}, {}, ""}};
  RunControl control;
  control.threads = 2;
  std::vector<uint8_t> inside(f.table.size()), region(f.table.size());
  for (StId s = 0; s < inside.size(); ++s) {
    inside[s] = f.table.status[s] == CellStatus::kInside;
    region[s] = inside[s] && s % 7 != 0;
  }
  EXPECT_TRUE(sliceRecursion(f.table.lattice, f.table.n_t, inside, ~0ull, control, &f.rec.U));
  f.rec.lw_last = f.rec.U.last;
  f.rec.worst.assign(f.table.size(), -1);
  for (std::size_t w = 0; w < f.spec.faults.size(); ++w) {
    TimeFault tf;
    const bool st = f.spec.faults[w].kind == FaultSpec::Kind::kStatic;
    EXPECT_TRUE(sliceRecursion(f.table.lattice, f.table.n_t, st ? region : inside,
                               movableJoints(f.spec.faults[w], 3), control, &tf.rec));
    for (StId s = 0; s < inside.size(); ++s) {
      if (!inside[s]) continue;
      if (f.rec.worst[s] < 0 || tf.rec.last[s] < f.rec.lw_last[s]) {
        f.rec.lw_last[s] = tf.rec.last[s];
        f.rec.worst[s] = static_cast<int16_t>(w);
      }
    }
    f.rec.faults.push_back(std::move(tf));
  }
  return f;
}

void fixChecksum(std::string* bytes) {
  const uint64_t sum = fnv1a64(std::string_view(*bytes).substr(0, bytes->size() - 8));
  std::memcpy(bytes->data() + bytes->size() - 8, &sum, 8);
}

TEST(TimeStore, RoundTripsEveryRecursionAndPath) {
  for (uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    // Seed 5: one n_d per joint (grid { n_d = [6, 8, 4] }), each axis keeps its own.
    const Fixture f = seed == 5 ? makeFixture(seed, {6, 8, 4}) : makeFixture(seed);
    const std::string bytes = encodeTimeRecoveryStore(f.spec, f.table, f.rec);
    EXPECT_EQ(bytes.size(), timeRecoveryStoreBytes(f.spec, f.table));
    TimeRecoveryStore st;
    const StageResult r = decodeTimeRecoveryStore(bytes, "mem", &st);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(st.spec_hash, f.spec.hash);
    EXPECT_EQ(st.n_t, 5);
    EXPECT_EQ(st.horizon, 1.0);
    EXPECT_EQ(st.status, f.table.status);
    EXPECT_EQ(st.file_bytes, bytes.size());
    EXPECT_EQ(st.file_fnv1a64, fnv1a64(bytes));
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(st.lattice.axis(j).n_d, f.table.lattice.axis(j).n_d) << j;
      EXPECT_EQ(st.lattice.axis(j).count, f.table.lattice.axis(j).count) << j;
    }
    ASSERT_EQ(st.faults.size(), 3u);
    EXPECT_EQ(st.faults[1].name, "frozen(1,3)");
    EXPECT_EQ(st.faults[1].frozen, (std::vector<int>{0, 2}));
    EXPECT_EQ(st.faults[2].kind, FaultSpec::Kind::kStatic);
    for (StId s = 0; s < f.table.size(); ++s) {
      const bool inside = f.table.status[s] == CellStatus::kInside;
      EXPECT_EQ(st.U.last[s], inside ? f.rec.U.last[s] : -1) << s;
      const CellId c = f.table.cellOf(s);
      const int k = f.table.sliceOf(s);
      for (int w = 0; w < 3; ++w) {
        EXPECT_EQ(st.faults[w].last[s], inside ? f.rec.faults[w].rec.last[s] : -1) << s;
        const TimeStoredPath p = st.path(st.faults[w], c, k);
        if (!inside) {
          EXPECT_TRUE(p.cells.empty());
          continue;
        }
        if (f.rec.faults[w].rec.last[s] < 0) {  // a static fault outside its region
          EXPECT_TRUE(p.violated);
          EXPECT_EQ(p.L, 0.0);
          continue;
        }
        const std::vector<StId> want = followHops(f.table, f.rec.faults[w].rec, c, k);
        ASSERT_EQ(p.cells.size(), want.size());
        for (std::size_t i = 0; i < want.size(); ++i) {
          EXPECT_EQ(p.cells[i], f.table.cellOf(want[i]));
          EXPECT_EQ(p.slices[i], f.table.sliceOf(want[i]));
        }
        EXPECT_EQ(p.L, sliceEnd(f.table, f.rec.faults[w].rec.last[s]));
      }
      if (inside) {
        const auto [lw, worst] = st.worst(c, k);
        EXPECT_EQ(lw, f.rec.lw_last[s]);
        EXPECT_EQ(worst, f.rec.worst[s]);
      }
    }
  }
}

// Version 3 files (one n_d for every axis, before per-joint n_d) are still read.
TEST(TimeStore, ReadsVersion3) {
  const Fixture f = makeFixture(6);
  const std::string v5 = encodeTimeRecoveryStore(f.spec, f.table, f.rec);
  TimeRecoveryStore a, b;
  ASSERT_TRUE(decodeTimeRecoveryStore(v5, "mem", &a).ok());
  const StageResult r = decodeTimeRecoveryStore(testing::asOneNdVersion(v5, 3), "mem", &b);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(b.lattice.axis(1).n_d, 6);
  EXPECT_EQ(b.status, a.status);
  EXPECT_EQ(b.U.last, a.U.last);
  for (int w = 0; w < 3; ++w) EXPECT_EQ(b.faults[w].last, a.faults[w].last) << w;
}

TEST(TimeStore, SliceOfATime) {
  TimeRecoveryStore st;
  st.n_t = 10;
  st.horizon = 1.0;
  EXPECT_EQ(st.sliceAt(0.0), 0);
  EXPECT_EQ(st.sliceAt(0.05), 0);
  EXPECT_EQ(st.sliceAt(0.3), 3);  // a slice edge: the later slice (3*1/10 is the double 0.3)
  EXPECT_EQ(st.sliceAt(0.29999999), 2);
  EXPECT_EQ(st.sliceAt(1.0), 9);  // T: the last slice
  EXPECT_EQ(st.sliceAt(1.0000001), -1);
  EXPECT_EQ(st.sliceAt(-0.0), 0);
  EXPECT_EQ(st.sliceAt(-1e-300), -1);
  EXPECT_EQ(st.sliceAt(std::nan("")), -1);
}

TEST(TimeStore, RefusesDamagedTruncatedAndForeignFiles) {
  const Fixture f = makeFixture(7);
  const std::string good = encodeTimeRecoveryStore(f.spec, f.table, f.rec);
  TimeRecoveryStore st;
  auto message = [&](const std::string& bytes) {
    return decodeTimeRecoveryStore(bytes, "out/r.lcrec", &st).message;
  };
  EXPECT_EQ(message(good.substr(0, 100)), "'out/r.lcrec' is truncated: expected " +
                                              std::to_string(good.size()) + " bytes, found 100");
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_EQ(message(flipped), "'out/r.lcrec' checksum mismatch: the file is corrupted");
  EXPECT_NE(message(good + "x").find("where its header says"), std::string::npos);
  std::string magic = good;
  magic[0] = 'X';
  EXPECT_EQ(message(magic), "'out/r.lcrec' is not an lcrun recovery file (bad magic)");
  std::string v9 = good;
  v9[8] = 9;
  fixChecksum(&v9);
  EXPECT_NE(message(v9).find("has format version 9; this lcrun reads versions 4 and 2 "
                             "(time-free) and 6, 5 and 3 (time-extended)"),
            std::string::npos);
  // Behind a valid checksum: a move along a frozen joint, off the region, a bad status.
  const std::size_t body = good.size() - 8 - f.table.size() * 5;  // status, U, 3 faults
  const uint64_t n = f.table.size();
  auto patched = [&](std::size_t at, uint8_t v) {
    std::string b = good;
    b[at] = static_cast<char>(v);
    fixChecksum(&b);
    return message(b);
  };
  EXPECT_NE(patched(body, 7).find("is corrupted: bad status at space-time cell 0"),
            std::string::npos);
  // A first-slice inside cell of frozen(2): a step along joint 2 (code 3 or 4).
  StId inside0 = 0;
  while (f.table.status[inside0] != CellStatus::kInside) ++inside0;
  EXPECT_NE(patched(body + 2 * n + inside0, 3).find("has a bad code at cell"), std::string::npos);
  // The last slice cannot move; a not-inside cell cannot carry a hop.
  StId last_inside = n - 1;
  while (f.table.status[last_inside] != CellStatus::kInside) --last_inside;
  EXPECT_NE(patched(body + n + last_inside, 0).find("a move from the last slice"),
            std::string::npos);
  StId outside = 0;
  while (f.table.status[outside] == CellStatus::kInside) ++outside;
  EXPECT_NE(patched(body + n + outside, 0xFE).find("inside cells and codes disagree"),
            std::string::npos);
  // An anchored fault never violates the task at once.
  EXPECT_NE(patched(body + 2 * n + inside0, 0xFD).find("only a static fault"), std::string::npos);
}

TEST(TimeStore, EachVersionRefusesTheOther) {
  const Fixture f = makeFixture(9);
  const std::string time_bytes = encodeTimeRecoveryStore(f.spec, f.table, f.rec);
  RecoveryStore v2;
  EXPECT_EQ(decodeRecoveryStore(time_bytes, "r.lcrec", &v2).message,
            "'r.lcrec' holds a time-extended run (format version 6): it answers at a time, so "
            "give one (lcrun query ... --t T)");
  // A time-free file: an empty recovery of the same lattice (no faults).
  CompiledSpec spec = f.spec;
  spec.faults.clear();
  const std::string free_bytes = encodeRecoveryStore(spec, f.table.lattice, RecoveryResult{});
  TimeRecoveryStore st;
  EXPECT_EQ(decodeTimeRecoveryStore(free_bytes, "r.lcrec", &st).message,
            "'r.lcrec' holds a time-free run (format version 4): it has no time axis, query it "
            "without --t");
}

}  // namespace
}  // namespace lc::runtime
