#pragma once
// Test helper: a recovery file of format version 4 or 5 rewritten as the version before
// per-joint n_d (2 or 3, docs/recovery_format.md): one n_d in the lattice header, 32-byte axis
// records. lcrun no longer writes those versions but still reads them.

#include <cstdint>
#include <cstring>
#include <string>

#include "runtime/recovery/store_format.h"

namespace lc::runtime::testing {

/// `bytes` (version 4 or 5, one n_d on every axis) as version `old_version` (2 or 3).
inline std::string asOneNdVersion(const std::string& bytes, uint32_t old_version) {
  uint32_t dims = 0, n_d = 0;
  std::memcpy(&dims, bytes.data() + 36, 4);
  std::memcpy(&n_d, bytes.data() + 48 + 16, 4);  // axis 1: k0 (8), count (4), flags (4), n_d
  std::string out = bytes.substr(0, 48);
  std::memcpy(out.data() + 8, &old_version, 4);
  std::memcpy(out.data() + 32, &n_d, 4);
  for (uint32_t j = 0; j < dims; ++j) {
    const std::string rec = bytes.substr(48 + 40 * j, 40);
    out += rec.substr(0, 16) + rec.substr(24, 16);  // without n_d and its reserved word
  }
  const std::size_t rest = 48 + 40 * dims;
  out += bytes.substr(rest, bytes.size() - 8 - rest);
  const uint64_t size = out.size() + 8;
  std::memcpy(out.data() + 16, &size, 8);
  const uint64_t sum = fnv1a64(out);
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return out;
}

}  // namespace lc::runtime::testing
