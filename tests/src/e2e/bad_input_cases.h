#pragma once
// The table of bad-input cases run by bad_input_e2e_test.cc. Each case: the files of its folder
// (s.lc, arm.yaml -- a valid planar two-link arm unless replaced -- and any others), setup runs
// that must succeed, edits to their outputs, the lcrun arguments, the exit code and the strings
// stderr must contain (the message and its file:line:col).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace lc::testing {

struct BadInputCase {
  const char* name;
  std::string spec = {};  ///< contents of {dir}/s.lc ("" = none)
  std::vector<std::pair<std::string, std::string>> files = {};
  std::vector<std::vector<std::string>> setup = {};
  std::vector<std::pair<std::string, std::function<void(const std::filesystem::path&)>>> edits = {};
  std::vector<std::string> args = {};
  int exit_code = 1;
  std::vector<std::string> expect = {};
};

inline const char* const kArmYaml =
    "name: arm\n"
    "units: { length: mm, angle: deg }\n"
    "convention: standard_dh\n"
    "joints:\n"
    "  - { name: shoulder, d: 0, a: 1000, alpha: 0, min: -170, max: 170 }\n"
    "  - { name: elbow,    d: 0, a: 800,  alpha: 0, min: -170, max: 170 }\n";

/// A valid spec over arm.yaml; line numbers are part of the cases' expectations.
inline const char* const kBaseSpec =
    "robot arm = \"arm.yaml\"\n"                   // 1
    "joints 1..2\n"                                // 2
    "param goal = [1200, 600, 0]\n"                // 3
    "param n_d = 12\n"                             // 4
    "let p = position(q)\n"                        // 5
    "let prox = (2000 - norm(p - goal)) / 2000\n"  // 6
    "task {\n"                                     // 7
    "  prox >= t\n"                                // 8
    "}\n"                                          // 9
    "grid { n_d = n_d }\n"                         // 10
    "fault frozen(j) for j in 1..2\n"              // 11
    "path ft from [10, 20]\n"                      // 12
    "baseline joint_interpolated\n";               // 13

/// kBaseSpec with 1-based line `line` replaced by `text` (which may hold several lines).
inline std::string baseWith(int line, const std::string& text) {
  std::string s = kBaseSpec;
  std::size_t begin = 0;
  for (int l = 1; l < line; ++l) begin = s.find('\n', begin) + 1;
  const std::size_t end = s.find('\n', begin);
  return s.replace(begin, end - begin, text);
}

inline std::string armWith(const std::string& from, const std::string& to) {
  std::string s = kArmYaml;
  s.replace(s.find(from), from.size(), to);
  return s;
}

/// Edits for stored-file cases.
inline std::function<void(const std::filesystem::path&)> truncateTo(double fraction) {
  return [fraction](const std::filesystem::path& p) {
    const auto size = std::filesystem::file_size(p);
    std::filesystem::resize_file(p, static_cast<std::uintmax_t>(size * fraction));
  };
}
inline std::function<void(const std::filesystem::path&)> flipByte(double fraction) {
  return [fraction](const std::filesystem::path& p) {
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    const auto size = std::filesystem::file_size(p);
    const auto at = static_cast<std::streamoff>(static_cast<double>(size - 1) * fraction);
    f.seekg(at);
    char c = 0;
    f.get(c);
    f.seekp(at);
    f.put(static_cast<char>(c ^ 0x5a));
  };
}
inline std::function<void(const std::filesystem::path&)> replaceWith(std::string text) {
  return [text](const std::filesystem::path& p) { std::ofstream(p, std::ios::binary) << text; };
}

}  // namespace lc::testing
