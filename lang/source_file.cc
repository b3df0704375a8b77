#include "lang/source_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lc::lang {

SourceFile::SourceFile(std::string path, std::string text)
    : path_(std::move(path)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (uint32_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

bool SourceFile::load(const std::string& path, SourceFile* out, std::string* error) {
  // Only regular files: a folder would read as empty and /dev/zero would never end. Offsets are
  // 32-bit, and nothing a user writes by hand comes near the cap.
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    *error = std::filesystem::is_directory(st) ? "it is a directory" : "it is not a regular file";
    return false;
  }
  constexpr std::uintmax_t kMaxBytes = 64u << 20;
  if (!ec && std::filesystem::exists(st)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxBytes) {
      *error = std::to_string(size) + " bytes is more than the 64 MiB a source file may have";
      return false;
    }
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (ec || !std::filesystem::exists(st)) {
      *error = "no such file";
    } else {
      *error = errno != 0 ? std::string(std::strerror(errno)) : std::string("it cannot be opened");
      error->front() = static_cast<char>(std::tolower(static_cast<unsigned char>(error->front())));
    }
    return false;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) {
    *error = "a read error";
    return false;
  }
  *out = SourceFile(path, buf.str());
  return true;
}

LineCol SourceFile::lineCol(uint32_t offset) const {
  offset = std::min<uint32_t>(offset, static_cast<uint32_t>(text_.size()));
  const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const uint32_t line = static_cast<uint32_t>(it - line_starts_.begin());  // 1-based
  return {line, offset - line_starts_[line - 1] + 1};
}

std::string_view SourceFile::lineText(uint32_t line) const {
  if (line == 0 || line > line_starts_.size()) return {};
  const uint32_t begin = line_starts_[line - 1];
  uint32_t end =
      line < line_starts_.size() ? line_starts_[line] : static_cast<uint32_t>(text_.size());
  while (end > begin && (text_[end - 1] == '\n' || text_[end - 1] == '\r')) --end;
  return std::string_view(text_).substr(begin, end - begin);
}

std::string_view SourceFile::slice(SourceRange r) const {
  const uint32_t n = static_cast<uint32_t>(text_.size());
  const uint32_t b = std::min(r.begin, n);
  const uint32_t e = std::min(std::max(r.end, b), n);
  return std::string_view(text_).substr(b, e - b);
}

uint32_t SourceFile::offsetOf(LineCol lc) const {
  const uint32_t n = static_cast<uint32_t>(text_.size());
  if (lc.line == 0) return 0;
  if (lc.line > line_starts_.size()) return n;
  const uint32_t start = line_starts_[lc.line - 1];
  const uint32_t line_end = lc.line < line_starts_.size() ? line_starts_[lc.line] : n;
  return std::min(start + (lc.col == 0 ? 0 : lc.col - 1), line_end);
}

std::string SourceFile::where(uint32_t offset) const {
  const LineCol lc = lineCol(offset);
  return path_ + ":" + std::to_string(lc.line) + ":" + std::to_string(lc.col);
}

}  // namespace lc::lang
