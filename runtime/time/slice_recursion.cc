#include "runtime/time/slice_recursion.h"

#include <algorithm>

#include "ir/units.h"
#include "runtime/exec/parallel_chunks.h"

namespace lc::runtime {

CellId applyMove(const Lattice& lattice, CellId c, int8_t code) {
  if (code == kHopStay) return c;
  if (code < 0) return kNoCell;
  const int j = (code - 1) / 2;
  return lattice.neighbour(c, j, (code - 1) % 2 == 0 ? -1 : +1);
}

CellTable sliceTable(const TimeTable& table, int k) {
  CellTable t;
  t.lattice = table.lattice;
  const uint64_t n = table.qCells();
  t.status.assign(table.status.begin() + static_cast<std::ptrdiff_t>(k * n),
                  table.status.begin() + static_cast<std::ptrdiff_t>((k + 1) * n));
  t.util_lo.assign(n, kNaN);
  t.util_hi = t.util_lo;
  return t;
}

bool sliceRecursion(const Lattice& lattice, int n_t, std::span<const uint8_t> region,
                    uint64_t movable, const RunControl& control, SliceRecursion* out) {
  const uint64_t n = lattice.cellCount64();
  const int dims = lattice.dims();
  out->last.assign(n * static_cast<uint64_t>(n_t), -1);
  out->hop.assign(n * static_cast<uint64_t>(n_t), kHopEnd);
  // Cell changes of each cell's optimal continuation, for the slice above and this one.
  std::vector<uint32_t> changes_above(n, 0), changes(n, 0);
  RunControl quiet = control;
  quiet.progress = nullptr;
  for (int k = n_t - 1; k >= 0; --k) {
    const uint64_t base = static_cast<uint64_t>(k) * n, above = base + n;
    const bool ok = runChunks(n, 4096, quiet, "recovery", [&](int) {
      return [&](uint64_t begin, uint64_t end) {
        for (uint64_t c = begin; c < end; ++c) {
          changes[c] = 0;
          if (!region[base + c]) continue;
          int16_t best_last = static_cast<int16_t>(k);
          int8_t best_hop = kHopEnd;
          uint32_t best_changes = 0;
          if (k + 1 < n_t) {
            for (int8_t code = 0; code <= maxMoveCode(dims); ++code) {
              if (code > 0 && !((movable >> ((code - 1) / 2)) & 1)) continue;
              const CellId s = applyMove(lattice, static_cast<CellId>(c), code);
              if (s == kNoCell || !region[above + s]) continue;
              const int16_t l = out->last[above + s];
              const uint32_t ch = changes_above[s] + (code != kHopStay ? 1u : 0u);
              // Strictly better only: the first in code order wins among equals.
              if (best_hop == kHopEnd || l > best_last || (l == best_last && ch < best_changes)) {
                best_last = l;
                best_hop = code;
                best_changes = ch;
              }
            }
          }
          out->last[base + c] = best_last;
          out->hop[base + c] = best_hop;
          changes[c] = best_changes;
        }
        return true;
      };
    });
    if (!ok) return false;
    std::swap(changes, changes_above);
  }
  return true;
}

}  // namespace lc::runtime
