#pragma once
// Outputs are written atomically: to "<path>.tmp.<16 random hex digits>" in the same folder
// (created with O_CREAT|O_EXCL|O_NOFOLLOW, so a link planted at a name lcrun might use is never
// written through), flushed, fsynced, then renamed over <path>; an interrupted run never leaves
// a half-written file. A <path> that is a symbolic link is refused, not replaced. The commands
// write their whole output set through src/io/output_folder.h, which uses these in a private
// staging folder.

#include <cstdint>
#include <string>
#include <string_view>

namespace lc::cli {

/// A file's size and FNV-1a 64 of its bytes (the same hash as runtime::fnv1a64).
struct FileDigest {
  uint64_t bytes = 0;
  uint64_t fnv1a64 = 0xcbf29ce484222325ull;  ///< the FNV-1a 64 offset basis: no bytes yet
};

/// Returns false with *error set ("cannot write 'out/x.csv': No space left on device").
/// *digest (optional) receives what was written.
bool writeFileAtomic(const std::string& path, std::string_view content, std::string* error,
                     FileDigest* digest = nullptr);
/// The streaming form, for outputs too large to build in memory (cells.csv): bytes go to a
/// temporary named as above through a buffer; commit() flushes, fsyncs and renames over <path>.
/// An object destroyed without a successful commit() removes its temporary. Not thread-safe.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// Appends data (buffered). Failures are remembered and reported by commit().
  void write(std::string_view data);
  /// True while no write has failed.
  bool ok() const { return error_.empty(); }
  /// Flushes, fsyncs and renames. False with *error set on any failure (then nothing replaced
  /// <path> and the temporary is gone). *digest (optional): what was written.
  bool commit(std::string* error, FileDigest* digest = nullptr);

 private:
  void flush();
  void fail(const char* what);

  std::string path_, tmp_, buffer_, error_;
  FileDigest digest_;
  int fd_ = -1;
  bool committed_ = false;
};

/// Creates a directory and its parents; false with *error on failure.
bool makeDirectories(const std::string& path, std::string* error);
/// Removes leftover temporaries of this process (called on cancellation).
void removeTemporaries();

}  // namespace lc::cli
