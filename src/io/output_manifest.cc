#include "src/io/output_manifest.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "runtime/recovery/recovery_store.h"
#include "src/io/output_folder.h"

namespace lc::cli {

namespace {

constexpr uint64_t kMaxManifestBytes = 16u << 20;

std::string inQuotes(const std::string& s) { return "'" + s + "'"; }

/// Why `j` is not a manifest lcrun wrote; "" when it is one.
std::string manifestProblem(const nlohmann::json& j) {
  if (j.is_discarded()) return "it is not JSON";
  if (!j.is_object()) return "it is not a JSON object";
  const auto format = j.find("format");
  if (format == j.end() || *format != kManifestFormat) {
    return std::string("it has no \"format\": \"") + kManifestFormat + "\"";
  }
  for (const char* key : {"run_id", "staging"}) {
    if (j.contains(key) && !j[key].is_string())
      return std::string("its \"") + key + "\" is not a string";
  }
  const auto files = j.find("files");
  if (files == j.end() || !files->is_object()) return "it has no \"files\" object";
  for (const auto& [name, entry] : files->items()) {
    const bool ok = entry.is_object() && entry.contains("bytes") &&
                    entry["bytes"].is_number_unsigned() && entry.contains("fnv1a64") &&
                    entry["fnv1a64"].is_string();
    if (!ok) {
      return "its entry \"" + name + "\" of \"files\" is " +
             (entry.is_object() ? std::string("an object without a whole \"bytes\" and a string "
                                              "\"fnv1a64\"")
                                : std::string("a ") + entry.type_name() +
                                      ", not {\"bytes\", "
                                      "\"fnv1a64\"}");
    }
  }
  return "";
}

uint64_t listedBytes(const nlohmann::json& entry) { return entry["bytes"].get<uint64_t>(); }

}  // namespace

std::string hex64(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(v));
  return b;
}

bool Manifest::lists(const std::string& name) const {
  return valid && json["files"].contains(name);
}

bool Manifest::ownsAsWritten(const std::string& dir, const std::string& name) const {
  if (!valid) return false;
  if (name == kManifestName) return true;
  if (!lists(name)) return false;
  const std::string path = dir + "/" + name;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return false;
  if (S_ISLNK(st.st_mode)) return true;
  const nlohmann::json& want = json["files"][name];
  if (!S_ISREG(st.st_mode) || static_cast<uint64_t>(st.st_size) != listedBytes(want)) return false;
  std::string text, error;
  if (!readRegularFile(path, listedBytes(want), &text, &error)) return false;
  return hex64(runtime::fnv1a64(text)) == want["fnv1a64"].get<std::string>();
}

Manifest readManifest(const std::string& dir) {
  Manifest m;
  std::string text, error;
  const std::string path = dir + "/" + kManifestName;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return m;
  if (!readRegularFile(path, kMaxManifestBytes, &text, &error)) {
    m.problem = error;
    return m;
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  m.problem = manifestProblem(j);
  if (!m.problem.empty()) return m;
  m.valid = true;
  m.json = std::move(j);
  return m;
}

bool checkOutputSet(const std::string& dir_arg, const std::vector<std::string>& names,
                    const std::vector<std::pair<std::string, FileDigest>>& known,
                    std::string* error) {
  std::string dir = dir_arg;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const std::string manifest_path = dir + "/" + kManifestName;
  struct stat st {};
  if (::lstat(manifest_path.c_str(), &st) != 0) return true;
  const Manifest m = readManifest(dir);
  if (!m.valid) {
    *error = inQuotes(manifest_path) + " is not a manifest lcrun wrote (" + m.problem +
             "); rerun lcrun into the folder";
    return false;
  }
  const std::string run = m.json.value("run_id", "?");
  for (const std::string& name : names) {
    const std::string path = dir + "/" + name;
    const bool listed = m.lists(name);
    const bool present = ::lstat(path.c_str(), &st) == 0;
    if (!listed && !present) continue;
    const std::string mixed = "; the folder mixes files of different runs: rerun lcrun into it";
    if (!listed) {
      *error = inQuotes(path) + " is not part of the set " + inQuotes(manifest_path) +
               " lists (run " + run + ")" + mixed;
      return false;
    }
    if (!present) {
      *error = inQuotes(path) + " is missing from the set " + inQuotes(manifest_path) +
               " lists (run " + run + ")" + mixed;
      return false;
    }
    const nlohmann::json& want = m.json["files"][name];
    const uint64_t want_bytes = listedBytes(want);
    const std::string want_hash = want["fnv1a64"].get<std::string>();
    FileDigest got;
    const auto k =
        std::find_if(known.begin(), known.end(), [&](const auto& e) { return e.first == name; });
    if (k != known.end()) {
      got = k->second;
    } else {
      std::string text;
      if (!readRegularFile(path, want_bytes, &text, error)) {
        *error = inQuotes(path) + " is not the file " + inQuotes(manifest_path) + " lists (run " +
                 run + ", " + std::to_string(want_bytes) + " bytes)" + mixed;
        return false;
      }
      got = {text.size(), runtime::fnv1a64(text)};
    }
    if (got.bytes != want_bytes || hex64(got.fnv1a64) != want_hash) {
      *error = inQuotes(path) + " is not the file " + inQuotes(manifest_path) + " lists (run " +
               run + ": " + std::to_string(want_bytes) + " bytes, FNV-1a " + want_hash +
               "; found " + std::to_string(got.bytes) + " bytes, " + hex64(got.fnv1a64) + ")" +
               mixed;
      return false;
    }
  }
  return true;
}

bool addToManifest(const std::string& dir, const std::string& name, const FileDigest& digest,
                   std::string* error) {
  Manifest m = readManifest(dir);
  if (!m.valid) return true;
  m.json["files"][name] = {{"bytes", digest.bytes}, {"fnv1a64", hex64(digest.fnv1a64)}};
  return writeFileAtomic((std::filesystem::path(dir) / kManifestName).string(),
                         m.json.dump(2) + "\n", error);
}

}  // namespace lc::cli
