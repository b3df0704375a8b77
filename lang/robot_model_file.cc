#include "lang/robot_model_file.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <system_error>

namespace lc::lang {
namespace {

/// The length of the UTF-8 sequence at s[i] (1..4), or 0 if it is not a valid one (overlong,
/// a surrogate, above U+10FFFF, cut short). *code: its code point.
std::size_t utf8Sequence(std::string_view s, std::size_t i, uint32_t* code) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  if (b0 < 0x80) {
    *code = b0;
    return 1;
  }
  std::size_t n = 0;
  uint32_t min = 0;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2, min = 0x80, *code = b0 & 0x1F;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3, min = 0x800, *code = b0 & 0x0F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4, min = 0x10000, *code = b0 & 0x07;
  } else {
    return 0;
  }
  if (s.size() - i < n) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0) != 0x80) return 0;
    *code = (*code << 6) | (b & 0x3F);
  }
  if (*code < min || *code > 0x10FFFF || (*code >= 0xD800 && *code <= 0xDFFF)) return 0;
  return n;
}

std::string lineAndColumn(std::string_view text, std::size_t at) {
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + at, '\n');
  const std::size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
  const std::size_t col =
      line_start == std::string_view::npos || at == 0 ? at + 1 : at - line_start;
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

/// The first non-blank byte after an optional UTF-8 byte order mark.
char firstMark(std::string_view text) {
  std::size_t p = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  p = text.find_first_not_of(" \t\r\n", p);
  return p == std::string_view::npos ? '\0' : text[p];
}

bool endsWithNoCase(const std::string& s, std::string_view tail) {
  if (s.size() < tail.size()) return false;
  return std::equal(
      tail.begin(), tail.end(), s.end() - static_cast<std::ptrdiff_t>(tail.size()),
      [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); });
}

}  // namespace

bool isXacroPath(const std::string& path) { return endsWithNoCase(path, ".xacro"); }

std::string robotPathOutsideRoot(const std::string& path, const std::string& root) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::canonical(root, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    return "the robot root '" + root + "' is not a folder (--robot-root)";
  }
  const fs::path file = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const std::string refused = "it is outside the robot root '" + root + "' (--robot-root)";
  if (ec) return refused;
  const auto [d, f] = std::mismatch(dir.begin(), dir.end(), file.begin(), file.end());
  return d == dir.end() && f != file.end() ? "" : refused;
}

std::string robotFileName(const SourceFile& src) { return "robot model '" + src.path() + "'"; }

std::string binaryTextProblem(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    uint32_t code = 0;
    const std::size_t n = utf8Sequence(text, i, &code);
    std::string what;
    if (n == 0) {
      what = "a byte that is not UTF-8 text";
    } else if (code == 0) {
      what = "a NUL byte";
    } else if ((code < 0x20 && code != '\t' && code != '\n' && code != '\r')) {
      what = "a control byte";
    } else if ((code == 0xFEFF && i > 0) || code == 0xFFFE || code == 0xFFFF) {
      what = "the character U+" + std::string(code == 0xFEFF   ? "FEFF"
                                              : code == 0xFFFE ? "FFFE"
                                                               : "FFFF");
    }
    if (!what.empty()) return what + " at " + lineAndColumn(text, i);
    i += n;
  }
  return "";
}

bool checkRobotFileKind(const SourceFile& src, RobotFormat expected, DiagnosticEngine& diags) {
  const std::string_view text = src.text();
  const std::string format = expected == RobotFormat::kUrdf ? "a URDF" : "a robot YAML";
  if (const std::string why = binaryTextProblem(text); !why.empty()) {
    diags.error(nullptr, {},
                robotFileName(src) + " is not " + format +
                    ": it is not a text "
                    "file (" +
                    why + ")");
    return false;
  }
  std::size_t xacro = std::min(text.find("xmlns:xacro"), text.find("<xacro:"));
  if (xacro != std::string_view::npos || isXacroPath(src.path())) {
    const std::string message = robotFileName(src) +
                                " is a xacro file: run xacro first "
                                "(xacro FILE > robot.urdf) and name the .urdf it writes";
    if (xacro == std::string_view::npos || firstMark(text) != '<') {
      diags.error(nullptr, {}, message);
    } else {
      if (text.compare(xacro, 1, "<") != 0) xacro = text.rfind('<', xacro);
      const auto at = static_cast<uint32_t>(xacro == std::string_view::npos ? 0 : xacro);
      diags.error(&src, {at, at}, message);
    }
    return false;
  }
  if (expected == RobotFormat::kYaml && firstMark(text) == '<') {
    diags.error(nullptr, {},
                robotFileName(src) +
                    " is XML, not a robot YAML: a URDF robot's "
                    "file name must end in .urdf");
    return false;
  }
  if (expected == RobotFormat::kUrdf && firstMark(text) != '<' && firstMark(text) != '\0') {
    diags.error(nullptr, {},
                robotFileName(src) +
                    " is not a URDF: it does not start with '<' "
                    "(a URDF is an XML file with a <robot> element)");
    return false;
  }
  return true;
}

}  // namespace lc::lang
