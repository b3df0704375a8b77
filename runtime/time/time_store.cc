#include "runtime/time/time_store.h"

#include <algorithm>
#include <cmath>

#include "ir/check.h"
#include "runtime/recovery/store_format.h"

namespace lc::runtime {

namespace {

using store::ByteReader;
using store::ByteWriter;
using store::fail;

constexpr int kMaxSlices = 10000;  // last slices are int16 (docs/time.md)

/// The code of space-time cell s under a recursion over `inside` cells: the hop, End, or (an
/// inside cell outside the fault's region) Violated.
uint8_t codeOf(const SliceRecursion& rec, bool inside, StId s) {
  if (!inside) return kTimeCodeNotInside;
  if (rec.last[s] < 0) return kTimeCodeViolated;
  if (rec.hop[s] == kHopEnd) return kTimeCodeEnd;
  return static_cast<uint8_t>(rec.hop[s]);
}

void putCodes(const TimeTable& table, const SliceRecursion& rec, ByteWriter* w) {
  std::string& bytes = w->bytes();
  for (StId s = 0; s < table.size(); ++s) {
    bytes.push_back(static_cast<char>(codeOf(rec, table.status[s] == CellStatus::kInside, s)));
  }
}

uint64_t headerBytes(const CompiledSpec& spec, const Lattice& lattice) {
  ByteWriter w;
  store::beginFile(store::kTimeExtendedVersion, spec.hash, spec.grid.origin, lattice, &w);
  for (const FaultSpec& f : spec.faults) store::putFaultIdentity(f, &w);
  // n_t, reserved, horizon, space-time cells, fault count; per fault its violated count.
  return w.bytes().size() + 4 + 4 + 8 + 8 + 4 + 8 * spec.faults.size();
}

}  // namespace

uint64_t timeRecoveryStoreBytes(const CompiledSpec& spec, const TimeTable& table) {
  return headerBytes(spec, table.lattice) + table.size() * (2 + spec.faults.size()) +
         store::kChecksumBytes;
}

std::string encodeTimeRecoveryStore(const CompiledSpec& spec, const TimeTable& table,
                                    const TimeRecoveryResult& rec) {
  LC_CHECK(rec.faults.size() == spec.faults.size(),
           "time recovery store: one recursion per fault expected");
  ByteWriter w;
  w.bytes().reserve(timeRecoveryStoreBytes(spec, table));
  store::beginFile(store::kTimeExtendedVersion, spec.hash, spec.grid.origin, table.lattice, &w);
  w.put<uint32_t>(static_cast<uint32_t>(table.n_t));
  w.put<uint32_t>(0);  // reserved
  w.put<double>(table.horizon);
  w.put<uint64_t>(table.size());
  w.put<uint32_t>(static_cast<uint32_t>(spec.faults.size()));
  for (std::size_t f = 0; f < spec.faults.size(); ++f) {
    store::putFaultIdentity(spec.faults[f], &w);
    uint64_t violated = 0;
    for (StId s = 0; s < table.size(); ++s) {
      violated += table.status[s] == CellStatus::kInside && rec.faults[f].rec.last[s] < 0;
    }
    w.put<uint64_t>(violated);
  }
  for (CellStatus st : table.status) w.put<uint8_t>(static_cast<uint8_t>(st));
  putCodes(table, rec.U, &w);
  for (const TimeFault& f : rec.faults) putCodes(table, f.rec, &w);
  return store::finishFile(&w);
}

namespace {

/// Every code: NotInside exactly off the inside cells; Violated only for a static fault; a move
/// one slice later (none from the last slice), along a joint the fault leaves free, to a cell
/// of the region (not NotInside, not Violated). Then the last slices, backward.
StageResult validateAndResolve(const TimeRecoveryStore& st, TimeStoredRecursion* rec,
                               const std::string& what) {
  const Lattice& lat = st.lattice;
  const uint64_t n = st.qCells();
  const int dims = lat.dims();
  const std::string who = rec->name.empty() ? std::string("U") : "fault '" + rec->name + "'";
  uint64_t violated = 0;
  for (int k = 0; k < st.n_t; ++k) {
    for (CellId c = 0; c < n; ++c) {
      const StId s = st.id(c, k);
      const uint8_t code = rec->code[s];
      const bool inside = st.status[s] == CellStatus::kInside;
      auto bad = [&](const char* why) {
        return fail(what + " is corrupted: " + who + " has a bad code at cell " +
                    std::to_string(c) + ", slice " + std::to_string(k) + " (" + why + ")");
      };
      if ((code == kTimeCodeNotInside) != !inside) return bad("inside cells and codes disagree");
      if (code == kTimeCodeNotInside || code == kTimeCodeEnd) continue;
      if (code == kTimeCodeViolated) {
        if (rec->name.empty() || rec->kind != FaultSpec::Kind::kStatic) {
          return bad("only a static fault violates the task at once");
        }
        ++violated;
        continue;
      }
      if (code > maxMoveCode(dims)) return bad("no such move");
      if (k + 1 >= st.n_t) return bad("a move from the last slice");
      if (code != kHopStay &&
          std::find(rec->frozen.begin(), rec->frozen.end(), (code - 1) / 2) != rec->frozen.end()) {
        return bad("a move along a frozen joint");
      }
      const CellId next = applyMove(lat, c, static_cast<int8_t>(code));
      if (next == kNoCell) return bad("a move off the lattice");
      const uint8_t to = rec->code[st.id(next, k + 1)];
      if (to == kTimeCodeNotInside || to == kTimeCodeViolated) {
        return bad("a move to a cell outside the region");
      }
    }
  }
  if (violated != rec->violated) {
    return fail(what + " is corrupted: " + who + " violated count mismatch");
  }
  rec->last.assign(rec->code.size(), -1);
  for (int k = st.n_t - 1; k >= 0; --k) {
    for (CellId c = 0; c < n; ++c) {
      const StId s = st.id(c, k);
      const uint8_t code = rec->code[s];
      if (code == kTimeCodeEnd) {
        rec->last[s] = static_cast<int16_t>(k);
      } else if (code <= maxMoveCode(dims)) {
        rec->last[s] = rec->last[st.id(applyMove(lat, c, static_cast<int8_t>(code)), k + 1)];
      }
    }
  }
  return {};
}

StageResult readCodes(ByteReader* r, uint64_t n, const std::string& what,
                      std::vector<uint8_t>* out) {
  const std::string_view b = r->getBytes(n);
  if (!r->ok()) return fail(what + " is corrupted: space-time data too short");
  out->assign(b.begin(), b.end());
  return {};
}

}  // namespace

StageResult decodeTimeRecoveryStore(std::string_view bytes, const std::string& name,
                                    TimeRecoveryStore* out) {
  const std::string what = store::quoted(name);
  store::FileHeader header;
  ByteReader r({}, 0);
  if (StageResult e = store::openFile(bytes, name, &header, &r); !e.ok()) return e;
  if (!store::isTimeExtendedVersion(header.version)) {
    return fail(what + " holds a time-free run (format version " + std::to_string(header.version) +
                "): it has no time axis, query it without --t");
  }
  *out = TimeRecoveryStore{};
  out->spec_hash = header.spec_hash;
  out->origin = header.origin;
  out->lattice = std::move(header.lattice);
  out->n_t = static_cast<int>(r.get<uint32_t>());
  r.get<uint32_t>();
  out->horizon = r.get<double>();
  const auto cells = r.get<uint64_t>();
  const auto n_faults = r.get<uint32_t>();
  if (!r.ok() || out->n_t < 1 || out->n_t > kMaxSlices || !std::isfinite(out->horizon) ||
      !(out->horizon > 0) || cells != out->qCells() * static_cast<uint64_t>(out->n_t) ||
      n_faults > 0x7fff) {
    return fail(what + " is corrupted: bad time axis header");
  }
  out->faults.resize(n_faults);
  for (TimeStoredRecursion& f : out->faults) {
    store::getFaultIdentity(&r, out->lattice.dims(), &f.name, &f.kind, &f.frozen);
    f.violated = r.get<uint64_t>();
    if (!r.ok()) return fail(what + " is corrupted: bad fault list");
  }
  std::vector<uint8_t> status;
  if (StageResult e = readCodes(&r, cells, what, &status); !e.ok()) return e;
  out->status.resize(cells);
  for (uint64_t s = 0; s < cells; ++s) {
    if (!isCellStatus(status[s])) {
      return fail(what + " is corrupted: bad status at space-time cell " + std::to_string(s));
    }
    out->status[s] = static_cast<CellStatus>(status[s]);
  }
  if (StageResult e = readCodes(&r, cells, what, &out->U.code); !e.ok()) return e;
  for (TimeStoredRecursion& f : out->faults) {
    if (StageResult e = readCodes(&r, cells, what, &f.code); !e.ok()) return e;
  }
  if (r.pos() != bytes.size() - store::kChecksumBytes) {
    return fail(what + " is corrupted: unexpected bytes at the end");
  }
  if (StageResult e = validateAndResolve(*out, &out->U, what); !e.ok()) return e;
  for (TimeStoredRecursion& f : out->faults) {
    if (StageResult e = validateAndResolve(*out, &f, what); !e.ok()) return e;
  }
  out->file_bytes = bytes.size();
  out->file_fnv1a64 = store::fileDigest(bytes);
  return {};
}

StageResult loadTimeRecoveryStore(const std::string& path, TimeRecoveryStore* out) {
  std::string bytes;
  if (StageResult e = store::readFile(path, &bytes); !e.ok()) return e;
  return decodeTimeRecoveryStore(bytes, path, out);
}

int TimeRecoveryStore::sliceAt(double t) const {
  if (!(t >= 0 && t <= horizon)) return -1;
  int k = std::min(n_t - 1, static_cast<int>(std::floor(t * n_t / horizon)));
  while (k + 1 < n_t && tLo(k + 1) <= t) ++k;
  while (k > 0 && tLo(k) > t) --k;
  return k;
}

int TimeRecoveryStore::faultIndex(const std::string& name) const {
  for (std::size_t w = 0; w < faults.size(); ++w) {
    if (store::sameFaultName(faults[w].name, name)) return static_cast<int>(w);
  }
  return -1;
}

TimeStoredPath TimeRecoveryStore::path(const TimeStoredRecursion& rec, CellId c, int k) const {
  TimeStoredPath p;
  StId s = id(c, k);
  if (rec.code[s] == kTimeCodeNotInside) return p;
  p.cells.push_back(c);
  p.slices.push_back(k);
  if (rec.code[s] == kTimeCodeViolated) {  // docs/semantics.md 9: L = 0 at once
    p.violated = true;
    return p;
  }
  while (rec.code[s] != kTimeCodeEnd) {  // validated on load: every hop one slice later
    c = applyMove(lattice, c, static_cast<int8_t>(rec.code[s]));
    ++k;
    s = id(c, k);
    p.cells.push_back(c);
    p.slices.push_back(k);
  }
  p.L = tHi(k);
  return p;
}

std::pair<int16_t, int> TimeRecoveryStore::worst(CellId c, int k) const {
  const StId s = id(c, k);
  int16_t lw = U.last[s];
  int w = -1;
  for (std::size_t f = 0; f < faults.size(); ++f) {  // as computeTimeRecovery: first on ties
    if (w < 0 || faults[f].last[s] < lw) {
      lw = faults[f].last[s];
      w = static_cast<int>(f);
    }
  }
  return {lw, w};
}

}  // namespace lc::runtime
