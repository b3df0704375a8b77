#include "runtime/recovery/recovery_result.h"

#include <algorithm>
#include <string>

#include "ir/check.h"
#include "ir/units.h"

namespace lc::runtime {

namespace {
constexpr uint32_t kUnset = 0xffffffffu;
}  // namespace

bool nextHopCode(const Lattice& lat, CellId c, int32_t next, uint8_t* code) {
  if (next == kRecTarget) {
    *code = kCodeTarget;
    return true;
  }
  if (next == kRecNotApplicable) {
    *code = kCodeNotApplicable;
    return true;
  }
  if (next == kRecViolated) {
    *code = kCodeViolated;
    return true;
  }
  const int64_t delta = static_cast<int64_t>(next) - static_cast<int64_t>(c);
  const int dir = delta > 0 ? 1 : -1;
  for (int j = 0; j < lat.dims(); ++j) {
    if (static_cast<uint64_t>(delta * dir) == lat.stride(j) &&
        lat.neighbour(c, j, dir) == static_cast<CellId>(next)) {
      *code = static_cast<uint8_t>(j * 2 + (dir > 0 ? 1 : 0));
      return true;
    }
    // Across a wrapping axis's seam the id moves the other way: a step up from the last cell
    // lands on the first (a lower id).
    if (lat.axis(j).wraps && lat.neighbour(c, j, -dir) == static_cast<CellId>(next)) {
      *code = static_cast<uint8_t>(j * 2 + (dir > 0 ? 0 : 1));
      return true;
    }
  }
  return false;
}

CellId FaultMotions::step(const Lattice& lat, CellId c, uint8_t code) {
  if (code >= kCodeViolated) return kNoCell;
  const int j = code >> 1;
  if (j >= lat.dims()) return kNoCell;
  return lat.neighbour(c, j, (code & 1) ? 1 : -1);
}

CellId FaultMotions::target(const Lattice& lat, CellId c, int* hops) const {
  if (hops) *hops = 0;
  if (c >= code.size()) return kNoCell;
  // eq. 11: follow the next hops to the target. A BFS tree has no cycles (a loaded file was
  // checked acyclic); the bound guards a corrupt array.
  for (std::size_t guard = 0; guard <= code.size(); ++guard) {
    const uint8_t k = code[c];
    if (k == kCodeTarget) return c;
    const CellId n = step(lat, c, k);
    if (n == kNoCell) return kNoCell;
    c = n;
    if (hops) ++*hops;
  }
  return kNoCell;
}

std::size_t FaultMotions::targetIndex(CellId t) const {
  return static_cast<std::size_t>(std::lower_bound(targets.begin(), targets.end(), t) -
                                  targets.begin());
}

void FaultMotions::longevity(const Lattice& lat, CellId c, double* L, double* L_lo) const {
  if (c < code.size() && code[c] == kCodeViolated) {
    *L = *L_lo = 0;
    return;
  }
  const CellId t = target(lat, c);
  if (t == kNoCell) {
    *L = *L_lo = kNaN;
    return;
  }
  const std::size_t k = targetIndex(t);
  *L = target_L[k];
  *L_lo = target_L_lo[k];
}

uint64_t FaultMotions::bytes() const {
  return code.size() + targets.size() * (sizeof(CellId) + 2 * sizeof(double));
}

void longevities(const Lattice& lat, const FaultMotions& f,
                 const std::function<void(CellId, double, double)>& fn) {
  const std::size_t n = f.code.size();
  std::vector<uint32_t> index(n, kUnset);  // c's target's index into f.targets, once known
  for (std::size_t k = 0; k < f.targets.size(); ++k) index[f.targets[k]] = static_cast<uint32_t>(k);
  std::vector<CellId> chain;
  for (std::size_t c0 = 0; c0 < n; ++c0) {
    const uint8_t code = f.code[c0];
    if (code == kCodeNotApplicable) {
      fn(static_cast<CellId>(c0), kNaN, kNaN);
      continue;
    }
    if (code == kCodeViolated) {
      fn(static_cast<CellId>(c0), 0, 0);
      continue;
    }
    chain.clear();
    CellId c = static_cast<CellId>(c0);
    while (index[c] == kUnset) {
      chain.push_back(c);
      c = FaultMotions::step(lat, c, f.code[c]);
      LC_CHECK(
          c != kNoCell && chain.size() <= n,
          "recovery: the motion from cell " + std::to_string(c0) + " does not end at a target");
    }
    for (CellId v : chain) index[v] = index[c];
    const uint32_t k = index[c0];
    fn(static_cast<CellId>(c0), f.target_L[k], f.target_L_lo[k]);
  }
}

FaultRecovery expandFault(const Lattice& lat, const FaultMotions& f) {
  const std::size_t n = f.code.size();
  FaultRecovery out;
  out.next.assign(n, kRecNotApplicable);
  out.L.assign(n, kNaN);
  out.L_lo.assign(n, kNaN);
  out.components = f.components;
  out.applicable = f.applicable;
  longevities(lat, f, [&](CellId c, double L, double L_lo) {
    const uint8_t code = f.code[c];
    if (code == kCodeNotApplicable) return;
    if (code == kCodeViolated) {
      out.next[c] = kRecViolated;
      ++out.violated;
    } else {
      out.next[c] =
          code == kCodeTarget ? kRecTarget : static_cast<int32_t>(FaultMotions::step(lat, c, code));
    }
    out.L[c] = L;
    out.L_lo[c] = L_lo;
  });
  return out;
}

FaultMotions compactFault(const Lattice& lat, const FaultRecovery& f) {
  const std::size_t n = f.next.size();
  FaultMotions out;
  out.code.resize(n);
  out.components = f.components;
  out.applicable = f.applicable;
  out.violated = f.violated;
  for (std::size_t c = 0; c < n; ++c) {
    LC_CHECK(nextHopCode(lat, static_cast<CellId>(c), f.next[c], &out.code[c]),
             "recovery: next hop of cell " + std::to_string(c) + " is not a face neighbour");
    if (f.next[c] == kRecTarget) {  // eq. 11: the longevity data lives at the targets
      out.targets.push_back(static_cast<CellId>(c));
      out.target_L.push_back(f.L[c]);
      out.target_L_lo.push_back(f.L_lo[c]);
    }
    if (f.next[c] != kRecNotApplicable) {  // in id order: the sums of the per-cell arrays
      out.sum_L += f.L[c];
      out.sum_L_lo += f.L_lo[c];
    }
  }
  return out;
}

}  // namespace lc::runtime
