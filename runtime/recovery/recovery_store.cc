#include "runtime/recovery/recovery_store.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "ir/check.h"

namespace lc::runtime {

namespace {

using store::ByteReader;
using store::ByteWriter;
using store::fail;
using store::quoted;

CellId codeTarget(const Lattice& lat, CellId c, uint8_t code) {
  return FaultMotions::step(lat, c, code);
}

void encodeHeader(const CompiledSpec& spec, const Lattice& lattice, const RecoveryResult& result,
                  ByteWriter* w) {
  store::beginFile(kRecoveryFormatVersion, spec.hash, spec.grid.origin, lattice, w);
  w->put<uint32_t>(static_cast<uint32_t>(spec.faults.size()));
  for (std::size_t f = 0; f < spec.faults.size(); ++f) {
    const FaultMotions& fr = result.faults[f];
    store::putFaultIdentity(spec.faults[f], w);
    w->put<uint32_t>(fr.components);
    w->put<uint64_t>(fr.applicable);
    w->put<uint64_t>(fr.targets.size());
  }
}

}  // namespace

uint64_t recoveryStoreBytes(const CompiledSpec& spec, const Lattice& lattice,
                            const RecoveryResult& result) {
  ByteWriter header;
  encodeHeader(spec, lattice, result, &header);
  uint64_t bytes = header.bytes().size() + store::kChecksumBytes;
  for (const FaultMotions& fr : result.faults) {
    bytes += lattice.cellCount64() + fr.targets.size() * 2 * sizeof(double);
  }
  return bytes;
}

std::string encodeRecoveryStore(const CompiledSpec& spec, const Lattice& lattice,
                                const RecoveryResult& result) {
  const std::size_t n = lattice.cellCount();
  ByteWriter w;
  w.bytes().reserve(recoveryStoreBytes(spec, lattice, result));  // one allocation, no doubling
  encodeHeader(spec, lattice, result, &w);
  for (const FaultMotions& fr : result.faults) {
    LC_CHECK(fr.code.size() == n, "recovery store: a fault's codes do not match the lattice");
    w.putBytes(fr.code.data(), n);
    for (std::size_t k = 0; k < fr.targets.size();
         ++k) {  // eq. 11: the longevity data lives at the targets
      w.put<double>(fr.target_L[k]);
      w.put<double>(fr.target_L_lo[k]);
    }
  }
  return store::finishFile(&w);
}

namespace {

StageResult decodeFaultHeaders(ByteReader* r, const std::string& what, RecoveryStore* out,
                               std::vector<uint64_t>* n_targets) {
  const auto n_faults = r->get<uint32_t>();
  if (!r->ok() || n_faults > 0x7fff) return fail(what + " is corrupted: bad fault count");
  out->faults.resize(n_faults);
  n_targets->resize(n_faults);
  for (StoredFault& f : out->faults) {
    store::getFaultIdentity(r, out->lattice.dims(), &f.name, &f.kind, &f.frozen);
    f.components = r->get<uint32_t>();
    f.applicable = r->get<uint64_t>();
    (*n_targets)[&f - out->faults.data()] = r->get<uint64_t>();
    if (!r->ok()) return fail(what + " is corrupted: bad fault list");
  }
  return {};
}

/// Every code must be a face step to an applicable cell along a joint the fault leaves free,
/// and following codes must end at a target (no cycles), so path() always terminates.
StageResult validateCodes(const Lattice& lat, const StoredFault& f, const std::string& what) {
  const std::size_t n = f.code.size();
  uint64_t applicable = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const uint8_t code = f.code[c];
    if (code == kCodeNotApplicable) continue;
    if (code == kCodeViolated) {
      if (f.kind != FaultSpec::Kind::kStatic) {
        return fail(what + " is corrupted: anchored fault '" + f.name + "' marks cell " +
                    std::to_string(c) + " violated");
      }
      continue;
    }
    ++applicable;
    if (code == kCodeTarget) continue;
    const CellId t = codeTarget(lat, static_cast<CellId>(c), code);
    const bool frozen_axis =
        std::find(f.frozen.begin(), f.frozen.end(), code >> 1) != f.frozen.end();
    // A next hop leads to a cell with a recovery motion (a target or another hop).
    const bool dead_end =
        t != kNoCell && (f.code[t] == kCodeNotApplicable || f.code[t] == kCodeViolated);
    if (t == kNoCell || frozen_axis || dead_end) {
      return fail(what + " is corrupted: fault '" + f.name + "' has a bad next hop at cell " +
                  std::to_string(c));
    }
  }
  if (applicable != f.applicable) {
    return fail(what + " is corrupted: fault '" + f.name + "' applicable count mismatch");
  }
  std::vector<uint8_t> state(n, 0);  // 0 unseen, 1 on the current chain, 2 ends at a target
  std::vector<CellId> chain;
  for (std::size_t c0 = 0; c0 < n; ++c0) {
    chain.clear();
    CellId c = static_cast<CellId>(c0);
    while (f.code[c] < kCodeViolated && state[c] == 0) {
      state[c] = 1;
      chain.push_back(c);
      c = codeTarget(lat, c, f.code[c]);
    }
    if (state[c] == 1) {
      return fail(what + " is corrupted: fault '" + f.name + "' has a cycle at cell " +
                  std::to_string(c));
    }
    for (CellId v : chain) state[v] = 2;
  }
  return {};
}

std::string formatStoredNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

StageResult decodeFaultBodies(ByteReader* r, const std::string& what,
                              const std::vector<uint64_t>& n_targets, RecoveryStore* out) {
  const std::size_t n = out->lattice.cellCount();
  for (std::size_t w = 0; w < out->faults.size(); ++w) {
    StoredFault& f = out->faults[w];
    const std::string_view code = r->getBytes(n);
    if (!r->ok()) return fail(what + " is corrupted: fault data too short");
    f.code.assign(code.begin(), code.end());
    for (std::size_t c = 0; c < n; ++c) {
      if (f.code[c] == kCodeTarget) f.targets.push_back(static_cast<CellId>(c));
    }
    if (f.targets.size() != n_targets[w]) {
      return fail(what + " is corrupted: fault '" + f.name + "' target count mismatch");
    }
    f.target_L.resize(f.targets.size());
    f.target_L_lo.resize(f.targets.size());
    for (std::size_t k = 0; k < f.targets.size(); ++k) {
      f.target_L[k] = r->get<double>();
      f.target_L_lo[k] = r->get<double>();
    }
    if (!r->ok()) return fail(what + " is corrupted: fault data too short");
    for (std::size_t k = 0; k < f.targets.size(); ++k) {
      // L_lo is util_lo of the target, L util_hi of its component's best (docs/semantics.md 5):
      // L_lo <= L; NaN fails every comparison.
      if (!(std::isfinite(f.target_L_lo[k]) && std::isfinite(f.target_L[k]) &&
            f.target_L_lo[k] <= f.target_L[k])) {
        return fail(what + " is damaged: fault '" + f.name + "' target cell " +
                    std::to_string(f.targets[k]) + " has L " + formatStoredNumber(f.target_L[k]) +
                    ", L_lo " + formatStoredNumber(f.target_L_lo[k]) +
                    " (a longevity is finite, with L_lo <= L)");
      }
    }
    if (StageResult v = validateCodes(out->lattice, f, what); !v.ok()) return v;
    f.violated = static_cast<uint64_t>(std::count(f.code.begin(), f.code.end(), kCodeViolated));
  }
  return {};
}

}  // namespace

StageResult decodeRecoveryStore(std::string_view bytes, const std::string& name,
                                RecoveryStore* out) {
  const std::string what = quoted(name);
  store::FileHeader header;
  ByteReader r({}, 0);
  if (StageResult e = store::openFile(bytes, name, &header, &r); !e.ok()) return e;
  if (!store::isTimeFreeVersion(header.version)) {
    return fail(what + " holds a time-extended run (format version " +
                std::to_string(header.version) +
                "): it answers at a time, so give one (lcrun query ... --t T)");
  }
  *out = RecoveryStore{};
  out->spec_hash = header.spec_hash;
  out->origin = header.origin;
  out->lattice = std::move(header.lattice);
  std::vector<uint64_t> n_targets;
  if (StageResult e = decodeFaultHeaders(&r, what, out, &n_targets); !e.ok()) return e;
  if (StageResult e = decodeFaultBodies(&r, what, n_targets, out); !e.ok()) return e;
  if (r.pos() != bytes.size() - store::kChecksumBytes) {
    return fail(what + " is corrupted: unexpected bytes at the end");
  }
  out->file_bytes = bytes.size();
  out->file_fnv1a64 = store::fileDigest(bytes);
  return {};
}

StageResult loadRecoveryStore(const std::string& path, RecoveryStore* out) {
  std::string bytes;
  if (StageResult e = store::readFile(path, &bytes); !e.ok()) return e;
  return decodeRecoveryStore(bytes, path, out);
}

StageResult checkStoreSpec(const RecoveryStore& store, uint64_t spec_hash,
                           const std::string& name) {
  return store::checkSpecHash(store.spec_hash, spec_hash, name, "lcrun recover");
}

int RecoveryStore::faultIndex(const std::string& name) const {
  for (std::size_t w = 0; w < faults.size(); ++w) {
    if (store::sameFaultName(faults[w].name, name)) return static_cast<int>(w);
  }
  return -1;
}

StoredPath RecoveryStore::path(int w, CellId start) const {
  const StoredFault& f = faults[w];
  StoredPath p;
  if (start >= f.code.size() || f.code[start] == kCodeNotApplicable) return p;
  CellId c = start;
  p.cells.push_back(c);
  if (f.code[start] == kCodeViolated) {  // docs/semantics.md 4: violated at once, L = 0
    p.violated = true;
    return p;
  }
  while (f.code[c] != kCodeTarget) {  // eq. 11: follow the next hops to the target
    c = codeTarget(lattice, c, f.code[c]);
    p.cells.push_back(c);
  }
  const auto k = std::lower_bound(f.targets.begin(), f.targets.end(), c) - f.targets.begin();
  p.L = f.target_L[k];
  p.L_lo = f.target_L_lo[k];
  return p;
}

}  // namespace lc::runtime
