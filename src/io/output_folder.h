#pragma once
// The output folder as one unit (docs/outputs.md). A run writes every file into a fresh private
// staging folder next to --out (".<name>.lcrun-new-XXXXXX", mode 0700, random name), adds
// manifest.json (the run id and every file's size and FNV-1a 64), then swaps the staging folder
// with --out in one renameat2(RENAME_EXCHANGE): at every instant --out is the previous complete
// set or the new complete set. Only then is the previous set removed, and only the files its
// manifest lists: the user's own files in --out are carried over into the new set (hard links),
// never deleted. A lock file next to --out (".<name>.lcrun.lock", flock) refuses a second
// concurrent writer. Links are never followed: --out itself must not be a symbolic link, files
// are created with O_CREAT|O_EXCL|O_NOFOLLOW inside the private staging folder.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "src/io/atomic_file.h"
#include "src/io/output_manifest.h"

namespace lc::cli {

// The names of the files a run writes (docs/outputs.md), for the writers and the readers.
inline constexpr const char* kResultsFile = "results.json";
inline constexpr const char* kRecoveryFile = "recovery.lcrec";
inline constexpr const char* kCellsFile = "cells.csv";
inline constexpr const char* kFtPathFile = "ft_path.csv";
inline constexpr const char* kJiPathFile = "ji_path.csv";
inline constexpr const char* kReportFile = "report.html";

class OutputFolder {
 public:
  OutputFolder() = default;
  /// Without a successful commit(): removes the staging folder and releases the lock; --out is
  /// left as it was.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Takes `dir` for this run: refuses a symbolic link, something that is not a folder, the
  /// working folder or a folder that holds it, a folder another lcrun is writing (the lock), and
  /// a folder holding a file lcrun did not write (no manifest lists it) under a name in
  /// `may_write` or holding a sub-folder or special file lcrun did not write. Removes what
  /// earlier killed runs left next to it, then makes the staging folder. Creates dir's parents.
  /// False with *error ("--out 'x' is a symbolic link ..."; with `from_spec`, the location of
  /// the spec's output block: "s.lc:9:3: output directory 'x' is ...").
  bool open(const std::string& dir, const std::vector<std::string>& may_write, std::string* error,
            const std::string& from_spec = "");

  const std::string& dir() const { return dir_; }
  /// A fresh random id, stamped into results.json ("run": {"id"}) and manifest.json.
  const std::string& runId() const { return run_id_; }
  /// Where output `name` is to be written (inside the staging folder).
  std::string stagedPath(const std::string& name) const;
  /// Writes `name` into the staging folder (created exclusively, never through a link, synced)
  /// and records its digest. False with *error ("cannot write 'out/x/results.json': ...").
  bool write(const std::string& name, std::string_view content, std::string* error);
  /// Records a file written to stagedPath(name) by another writer (cells.csv, streamed).
  void record(const std::string& name, const FileDigest& digest);

  /// Carries the user's files over, writes manifest.json (`facts` added to it), swaps the
  /// staging folder into place and removes the previous set. False with *error when nothing was
  /// replaced. *warnings: what was kept that the user should know about.
  bool commit(const nlohmann::json& facts, std::string* error, std::vector<std::string>* warnings);

 private:
  void release();

  std::string dir_, parent_, staging_, lock_path_, run_id_;
  std::string base_;  ///< the stem of the names lcrun keeps next to dir_ (stemFor)
  std::vector<std::pair<std::string, FileDigest>> files_;
  std::vector<std::string> may_write_, warnings_;
  std::vector<std::string> created_parents_;  ///< made by open(), deepest last
  int lock_fd_ = -1;
  bool committed_ = false;
};

/// The default output folder's name for a spec name: '/', '\\', control bytes and the dots the
/// name starts with replaced by '_' ("..": "__", ".hidden": "_hidden"), so out/<name> is
/// always a folder of its own inside out/.
std::string folderNameFor(const std::string& spec_name);

/// Reads a regular file whole, once, after refusing anything else (a FIFO, a device, a folder)
/// without blocking and anything larger than max_bytes. False with *error ("'x' is not a
/// regular file (a FIFO)").
bool readRegularFile(const std::string& path, uint64_t max_bytes, std::string* out,
                     std::string* error);

}  // namespace lc::cli
