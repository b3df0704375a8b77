#pragma once
// manifest.json of an output folder (docs/outputs.md): what lcrun wrote there, each file's size
// and FNV-1a 64. Read by the output folder (which files are lcrun's to replace) and by query
// (whether the folder holds one run's set).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/io/atomic_file.h"

namespace lc::cli {

inline constexpr const char* kManifestName = "manifest.json";
inline constexpr const char* kManifestFormat = "lcrun output set";

/// "0x" and 16 hex digits: how the manifest spells a digest.
std::string hex64(uint64_t v);

/// A manifest lcrun wrote, or nothing (absent, not a regular file, not lcrun's JSON).
struct Manifest {
  bool valid = false;
  /// Why a manifest.json that exists is not lcrun's ("its entry \"results.json\" is a string").
  std::string problem;
  nlohmann::json json;

  bool lists(const std::string& name) const;
  /// Whether `dir`/`name` is lcrun's as written: manifest.json itself, or listed and still the
  /// listed file (a link at a listed name is lcrun's to remove: it never writes through one).
  /// A listed file the user edited since is theirs.
  bool ownsAsWritten(const std::string& dir, const std::string& name) const;
  /// Listed, but no longer the file the manifest lists (the user edited it).
  bool editedSince(const std::string& dir, const std::string& name) const {
    return lists(name) && !ownsAsWritten(dir, name);
  }
};

/// The manifest in `dir`; valid only when it is lcrun's: the format, a string run id and
/// staging name, every "files" entry {bytes: whole number, fnv1a64: string}.
Manifest readManifest(const std::string& dir);

/// The set `dir` holds, checked against its manifest (query): false with *error when
/// manifest.json exists and a file in `names` is missing from it, or present with another size
/// or digest than it lists ("the folder mixes two runs"). `known` gives digests the caller has
/// already computed (recovery.lcrec while loading it), so no file is read twice. A folder
/// without manifest.json passes (a file copied by hand, an older lcrun).
bool checkOutputSet(const std::string& dir, const std::vector<std::string>& names,
                    const std::vector<std::pair<std::string, FileDigest>>& known,
                    std::string* error);

/// Adds (or replaces) `name` with `digest` in `dir`'s manifest, written atomically; a folder
/// without a valid manifest is left as it is (true). False with *error when it cannot write.
bool addToManifest(const std::string& dir, const std::string& name, const FileDigest& digest,
                   std::string* error);

}  // namespace lc::cli
