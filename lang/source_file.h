#pragma once
// A source file held in memory. Locations are byte offsets; line and column come from the
// line table only when a diagnostic is rendered.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lc::lang {

/// A half-open byte range [begin, end) in one SourceFile.
struct SourceRange {
  uint32_t begin = 0;
  uint32_t end = 0;
};

struct LineCol {
  uint32_t line = 1;  ///< 1-based
  uint32_t col = 1;   ///< 1-based, in bytes
};

class SourceFile {
 public:
  SourceFile(std::string path, std::string text);
  /// Reads a file; returns false if it cannot be read, with *error saying why without naming
  /// the file ("no such file", "it is a directory"): the caller says which file it was.
  static bool load(const std::string& path, SourceFile* out, std::string* error);

  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }
  LineCol lineCol(uint32_t offset) const;
  /// The text of a 1-based line, without its newline.
  std::string_view lineText(uint32_t line) const;
  std::string_view slice(SourceRange r) const;
  /// Byte offset of a 1-based line and column (clamped into the file; the inverse of lineCol).
  uint32_t offsetOf(LineCol lc) const;
  /// "path:line:col" of an offset.
  std::string where(uint32_t offset) const;

 private:
  std::string path_;
  std::string text_;
  std::vector<uint32_t> line_starts_;
};

}  // namespace lc::lang
