// The stored recovery motions: round trip, paths, and refusal of damaged or foreign files.
#include "runtime/recovery/recovery_store.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "ir/units.h"
#include "runtime/recovery/recovery.h"
#include "tests/runtime/recovery_fixtures.h"
#include "tests/runtime/store_versions.h"

namespace lc::runtime {
namespace {

using testing::randomTable;

struct Fixture {
  CompiledSpec spec;
  CellTable table;
  std::vector<FaultRecovery> full;  ///< per fault, with a value per cell
  RecoveryResult result;            ///< the same as the run keeps them
};

/// result from full: each fault compacted, then Lw and the worst fault.
void keep(Fixture* f) {
  f->result.faults.clear();
  for (const FaultRecovery& fr : f->full) {
    f->result.faults.push_back(compactFault(f->table.lattice, fr));
  }
  combineWorstCase(f->table.lattice, &f->result);
}

/// Three faults on a random 4-joint table: frozen(2), frozen(1,3) and a static one whose
/// region drops every fifth inside cell.
Fixture makeFixture(uint32_t seed) {
  Fixture f;
  f.table = randomTable({5, 4, 6, 3}, 0.7, seed);
  f.spec.hash = 0x1234abcd5678ef90ull;
  f.spec.grid.n_d = 12;
  FaultSpec a{"frozen(2)", FaultSpec::Kind::kFrozen, {1}, {}, ""};
  FaultSpec b{"frozen(1,3)", FaultSpec::Kind::kFrozen, {0, 2}, {}, ""};
  FaultSpec s{"box_in_the_way", FaultSpec::Kind::kStatic, {}, {}, ""};
  f.spec.faults = {a, b, s};
  RunControl rc;
  rc.threads = 2;
  f.full.resize(3);
  EXPECT_TRUE(recoverFrozen(f.table, a.frozen, rc, &f.full[0]).ok());
  EXPECT_TRUE(recoverFrozen(f.table, b.frozen, rc, &f.full[1]).ok());
  std::vector<uint8_t> region(f.table.status.size());
  for (CellId c = 0; c < region.size(); ++c) region[c] = f.table.inside(c) && c % 5 != 0;
  EXPECT_TRUE(recoverInRegion(f.table, region, rc, &f.full[2]).ok());
  keep(&f);
  return f;
}

bool sameValue(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// Rewrites the trailing checksum so a deliberately inconsistent file passes the envelope.
void fixChecksum(std::string* bytes) {
  const uint64_t sum = fnv1a64(std::string_view(*bytes).substr(0, bytes->size() - 8));
  std::memcpy(bytes->data() + bytes->size() - 8, &sum, 8);
}

TEST(RecoveryStore, RoundTripsEveryFault) {
  const Fixture f = makeFixture(3);
  const std::string bytes = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  RecoveryStore store;
  const StageResult r = decodeRecoveryStore(bytes, "mem", &store);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(store.spec_hash, f.spec.hash);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(store.lattice.axis(j).n_d, 12) << j;
  EXPECT_EQ(store.lattice.cellCount64(), f.table.lattice.cellCount64());
  ASSERT_EQ(store.faults.size(), 3u);
  EXPECT_EQ(store.faults[1].name, "frozen(1,3)");
  EXPECT_EQ(store.faults[1].frozen, (std::vector<int>{0, 2}));
  EXPECT_EQ(store.faults[2].kind, FaultSpec::Kind::kStatic);
  for (int w = 0; w < 3; ++w) {
    const FaultRecovery back = store.expand(w);
    const FaultRecovery& orig = f.full[w];
    EXPECT_EQ(back.next, orig.next) << w;
    EXPECT_EQ(back.components, orig.components);
    EXPECT_EQ(back.applicable, orig.applicable);
    EXPECT_EQ(back.violated, orig.violated);
    EXPECT_EQ(orig.violated > 0, w == 2) << "only the static fault violates (c % 5 == 0)";
    for (std::size_t c = 0; c < orig.L.size(); ++c) {
      ASSERT_TRUE(sameValue(back.L[c], orig.L[c]) && sameValue(back.L_lo[c], orig.L_lo[c]))
          << "fault " << w << " cell " << c;
    }
  }
}

TEST(RecoveryStore, PathsFollowTheNextHops) {
  const Fixture f = makeFixture(4);
  RecoveryStore store;
  ASSERT_TRUE(
      decodeRecoveryStore(encodeRecoveryStore(f.spec, f.table.lattice, f.result), "mem", &store)
          .ok());
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    const CellId c = rng() % f.table.lattice.cellCount();
    const int w = static_cast<int>(rng() % 3);
    const StoredPath p = store.path(w, c);
    const FaultRecovery& orig = f.full[w];
    if (orig.next[c] == kRecNotApplicable) {
      EXPECT_TRUE(p.cells.empty());
      continue;
    }
    if (orig.next[c] == kRecViolated) {  // docs/semantics.md 4: no motion, L = 0
      EXPECT_EQ(p.cells, std::vector<CellId>{c});
      EXPECT_TRUE(p.violated);
      EXPECT_EQ(p.L, 0.0);
      EXPECT_EQ(p.L_lo, 0.0);
      continue;
    }
    EXPECT_FALSE(p.violated);
    ASSERT_FALSE(p.cells.empty());
    EXPECT_EQ(p.cells.front(), c);
    for (std::size_t i = 0; i + 1 < p.cells.size(); ++i) {
      EXPECT_EQ(orig.next[p.cells[i]], static_cast<int32_t>(p.cells[i + 1]));
    }
    EXPECT_EQ(orig.next[p.cells.back()], kRecTarget);
    EXPECT_EQ(p.L, orig.L[c]);
    EXPECT_EQ(p.L_lo, orig.L_lo[c]);
  }
}

/// A continuous joint 1 (a wrapping axis, docs/semantics.md 3): its flag is stored, next hops
/// across the seam (code "down" from the first cell to the last, "up" from the last to the
/// first) round-trip, and a file whose flag is cleared is refused, not misread.
TEST(RecoveryStore, RoundTripsStepsAcrossTheSeam) {
  Fixture f;
  f.table = randomTable({12, 4, 3}, 0.8, 17, {0});
  f.spec.hash = 42;
  f.spec.grid.n_d = 12;
  FaultSpec a{"frozen(2)", FaultSpec::Kind::kFrozen, {1}, {}, ""};
  FaultSpec b{"frozen(2,3)", FaultSpec::Kind::kFrozen, {1, 2}, {}, ""};
  f.spec.faults = {a, b};
  RunControl rc;
  f.full.resize(2);
  ASSERT_TRUE(recoverFrozen(f.table, a.frozen, rc, &f.full[0]).ok());
  ASSERT_TRUE(recoverFrozen(f.table, b.frozen, rc, &f.full[1]).ok());
  keep(&f);
  const Lattice& lat = f.table.lattice;
  int seam_steps = 0;
  for (const FaultRecovery& fr : f.full) {
    for (CellId c = 0; c < lat.cellCount(); ++c) {
      if (fr.next[c] < 0) continue;
      const int32_t x = lat.coord(c, 0), y = lat.coord(static_cast<CellId>(fr.next[c]), 0);
      seam_steps += (x == 0 && y == 11) || (x == 11 && y == 0);
    }
  }
  ASSERT_GT(seam_steps, 0) << "the table has no recovery step across the seam to test";
  const std::string bytes = encodeRecoveryStore(f.spec, lat, f.result);
  RecoveryStore store;
  const StageResult r = decodeRecoveryStore(bytes, "mem", &store);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(store.lattice.axis(0).wraps);
  EXPECT_FALSE(store.lattice.axis(1).wraps);
  for (int w = 0; w < 2; ++w) EXPECT_EQ(store.expand(w).next, f.full[w].next) << w;
  // The flags word of axis 1 (offset 48 + 12): cleared, the seam steps point off the lattice.
  std::string cleared = bytes;
  ASSERT_EQ(cleared[60], 1);
  cleared[60] = 0;
  fixChecksum(&cleared);
  EXPECT_NE(decodeRecoveryStore(cleared, "f", &store).message.find("corrupted"), std::string::npos);
  std::string unknown = bytes;  // a flag bit this version does not know
  unknown[60] = 3;
  fixChecksum(&unknown);
  EXPECT_NE(decodeRecoveryStore(unknown, "f", &store).message.find("bad lattice header"),
            std::string::npos);
}

// grid { n_d = [12, 8, 6] } (docs/semantics.md 3): 30, 45 and 60 deg cells, the last joint a
// full turn; each axis keeps its own n_d through the file (format version 4).
TEST(RecoveryStore, KeepsOneNdPerJoint) {
  const std::vector<JointSpec> joints = {{"a", 0, -kPi, 0},           // 6 cells of 30 deg
                                         {"b", 1, -kPi, kPi / 2},     // 6 cells of 45 deg
                                         {"c", 2, -kPi, kPi, true}};  // 6 cells of 60 deg
  Fixture f;
  f.table = randomTable(Lattice(joints, std::vector<int>{12, 8, 6}, -kPi), 0.8, 21);
  ASSERT_EQ(f.table.lattice.cellCount(), 216u);
  f.spec.hash = 42;
  f.spec.grid.n_d = 0;
  f.spec.grid.n_d_joints = {12, 8, 6};
  f.spec.faults = {{"frozen(1)", FaultSpec::Kind::kFrozen, {0}, {}, ""},
                   {"frozen(3)", FaultSpec::Kind::kFrozen, {2}, {}, ""}};
  RunControl rc;
  f.full.resize(2);
  for (int w = 0; w < 2; ++w) {
    ASSERT_TRUE(recoverFrozen(f.table, f.spec.faults[w].frozen, rc, &f.full[w]).ok());
  }
  keep(&f);
  const std::string bytes = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  RecoveryStore store;
  ASSERT_TRUE(decodeRecoveryStore(bytes, "mem", &store).ok());
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(store.lattice.axis(j).n_d, (std::vector<int>{12, 8, 6})[j]) << j;
    EXPECT_EQ(store.lattice.axis(j).count, 6) << j;
    EXPECT_EQ(store.lattice.axis(j).width, f.table.lattice.axis(j).width) << j;
  }
  EXPECT_TRUE(store.lattice.axis(2).wraps);
  for (int w = 0; w < 2; ++w) EXPECT_EQ(store.expand(w).next, f.full[w].next) << w;
  // The header word where versions 2 and 3 kept the one n_d is reserved now.
  std::string word = bytes;
  word[32] = 12;
  fixChecksum(&word);
  EXPECT_NE(decodeRecoveryStore(word, "f", &store).message.find("bad lattice header"),
            std::string::npos);
  // An axis n_d that does not give its width (axis 2's n_d, at 48 + 40 + 16, from 8 to 9).
  std::string other = bytes;
  ASSERT_EQ(other[48 + 40 + 16], 8);
  other[48 + 40 + 16] = 9;
  fixChecksum(&other);
  EXPECT_EQ(decodeRecoveryStore(other, "f", &store).message,
            "'f' is corrupted: its lattice axis 2 does not match n_d and the origin");
}

// Files of version 2 (one n_d for every axis, before per-joint n_d) are still read.
TEST(RecoveryStore, ReadsVersion2) {
  const Fixture f = makeFixture(4);
  const std::string v4 = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  const std::string v2 = testing::asOneNdVersion(v4, 2);
  EXPECT_EQ(v2.size(), v4.size() - 8 * 4);
  RecoveryStore a, b;
  ASSERT_TRUE(decodeRecoveryStore(v4, "mem", &a).ok());
  const StageResult r = decodeRecoveryStore(v2, "mem", &b);
  ASSERT_TRUE(r.ok()) << r.message;
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(b.lattice.axis(j).n_d, 12);
    EXPECT_EQ(b.lattice.axis(j).k0, a.lattice.axis(j).k0);
    EXPECT_EQ(b.lattice.axis(j).count, a.lattice.axis(j).count);
  }
  for (int w = 0; w < 3; ++w) EXPECT_EQ(b.expand(w).next, a.expand(w).next) << w;
}

TEST(RecoveryStore, FaultNamesIgnoreSpaces) {
  const Fixture f = makeFixture(5);
  RecoveryStore store;
  ASSERT_TRUE(
      decodeRecoveryStore(encodeRecoveryStore(f.spec, f.table.lattice, f.result), "mem", &store)
          .ok());
  EXPECT_EQ(store.faultIndex("frozen(1, 3)"), 1);
  EXPECT_EQ(store.faultIndex("frozen(2)"), 0);
  EXPECT_EQ(store.faultIndex("frozen(3)"), -1);
}

TEST(RecoveryStore, IsCompact) {
  const Fixture f = makeFixture(6);
  const std::string bytes = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  const double per_cell_fault =
      static_cast<double>(bytes.size()) / (f.table.lattice.cellCount() * f.spec.faults.size());
  // One code byte per cell plus 16 bytes per target and the header; this table has many ties.
  EXPECT_LT(per_cell_fault, 5.0);
}

TEST(RecoveryStore, RefusesTruncatedFiles) {
  const Fixture f = makeFixture(7);
  const std::string bytes = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  RecoveryStore store;
  for (std::size_t len : {bytes.size() - 1, bytes.size() / 2, std::size_t{30}}) {
    const StageResult r = decodeRecoveryStore(bytes.substr(0, len), "out/x/recovery.lcrec", &store);
    EXPECT_EQ(r.message, "'out/x/recovery.lcrec' is truncated: expected " +
                             std::to_string(bytes.size()) + " bytes, found " + std::to_string(len));
  }
  EXPECT_EQ(decodeRecoveryStore(bytes.substr(0, 12), "f", &store).message,
            "'f' is truncated: expected at least 24 bytes, found 12");
  EXPECT_EQ(decodeRecoveryStore(bytes.substr(0, 3), "f", &store).message,
            "'f' is not an lcrun recovery file (bad magic)");
}

TEST(RecoveryStore, RefusesCorruptedFiles) {
  const Fixture f = makeFixture(8);
  const std::string bytes = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  RecoveryStore store;
  for (std::size_t at : {std::size_t{40}, bytes.size() / 2, bytes.size() - 3}) {
    std::string bad = bytes;
    bad[at] ^= 0x10;
    EXPECT_EQ(decodeRecoveryStore(bad, "f", &store).message,
              "'f' checksum mismatch: the file is corrupted")
        << at;
  }
  EXPECT_NE(decodeRecoveryStore(bytes + "xx", "f", &store).message.find("corrupted"),
            std::string::npos);
  std::string v1 = bytes;  // version 1 had no "violated" code: refused, not misread
  v1[8] = 1;
  EXPECT_NE(decodeRecoveryStore(v1, "f", &store).message.find("format version 1"),
            std::string::npos);
}

TEST(RecoveryStore, ValidatesContentBehindAGoodChecksum) {
  const Fixture f = makeFixture(9);
  const std::string bytes = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  const std::size_t n = f.table.lattice.cellCount();
  // The fault bodies are the file's tail: per fault n code bytes and 16 bytes per target.
  std::size_t body = bytes.size() - 8;
  for (const FaultRecovery& fr : f.full) {
    body -= n + 16 * std::count(fr.next.begin(), fr.next.end(), kRecTarget);
  }
  const FaultRecovery& fr = f.full[0];
  // c -> t -> ... with t not a target.
  CellId c = 0;
  while (fr.next[c] < 0 || fr.next[fr.next[c]] < 0) ++c;
  const auto t = static_cast<CellId>(fr.next[c]);
  RecoveryStore store;
  // A next hop along the frozen joint 2 (code 2 or 3) is impossible under frozen(2).
  std::string bad = bytes;
  bad[body + c] = 3;
  fixChecksum(&bad);
  EXPECT_EQ(decodeRecoveryStore(bad, "f", &store).message,
            "'f' is corrupted: fault 'frozen(2)' has a bad next hop at cell " + std::to_string(c));
  // t pointing back at c (same joint, other direction): a cycle.
  bad = bytes;
  bad[body + t] = static_cast<char>(bytes[body + c] ^ 1);
  fixChecksum(&bad);
  EXPECT_NE(decodeRecoveryStore(bad, "f", &store).message.find("has a cycle at cell"),
            std::string::npos);
}

TEST(RecoveryStore, RefusesLongevitiesOutOfRangeBehindAGoodChecksum) {
  const Fixture f = makeFixture(9);
  const std::string bytes = encodeRecoveryStore(f.spec, f.table.lattice, f.result);
  const std::size_t n = f.table.lattice.cellCount();
  std::size_t body = bytes.size() - 8;  // as above: the fault bodies are the file's tail
  for (const FaultRecovery& fr : f.full) {
    body -= n + 16 * std::count(fr.next.begin(), fr.next.end(), kRecTarget);
  }
  ASSERT_GT(std::count(f.full[0].next.begin(), f.full[0].next.end(), kRecTarget), 0);
  const std::size_t at = body + n;  // L, L_lo of frozen(2)'s first target
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [L, L_lo] : std::vector<std::pair<double, double>>{
           {-5.0, 7.0}, {nan, 0.0}, {1.0, nan}, {0.5, 0.75}, {inf, 0.0}}) {
    SCOPED_TRACE(std::to_string(L) + " " + std::to_string(L_lo));
    std::string bad = bytes;
    std::memcpy(bad.data() + at, &L, 8);
    std::memcpy(bad.data() + at + 8, &L_lo, 8);
    fixChecksum(&bad);
    RecoveryStore store;
    const StageResult r = decodeRecoveryStore(bad, "f", &store);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.message.find("'f' is damaged: fault 'frozen(2)' target cell "), std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("(a longevity is finite, with L_lo <= L)"), std::string::npos)
        << r.message;
  }
}

TEST(RecoveryStore, RefusesAnotherSpec) {
  const Fixture f = makeFixture(10);
  RecoveryStore store;
  ASSERT_TRUE(
      decodeRecoveryStore(encodeRecoveryStore(f.spec, f.table.lattice, f.result), "f", &store)
          .ok());
  EXPECT_TRUE(checkStoreSpec(store, f.spec.hash, "f").ok());
  EXPECT_EQ(checkStoreSpec(store, 1, "out/r.lcrec").message,
            "'out/r.lcrec' was written for another spec (hash 0x1234abcd5678ef90, this spec has "
            "0x0000000000000001); rerun lcrun recover");
}

TEST(RecoveryStore, ReportsUnreadableFiles) {
  RecoveryStore store;
  EXPECT_EQ(loadRecoveryStore("/nonexistent/recovery.lcrec", &store).message,
            "cannot read '/nonexistent/recovery.lcrec': No such file or directory");
}

}  // namespace
}  // namespace lc::runtime
