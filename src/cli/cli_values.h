#pragma once
// Values typed on the command line: number lists (--at), memory sizes (--max-memory). (The
// CLI11 checks of single options are in src/cli/command_line.cc.)

#include <cstdint>
#include <string>
#include <vector>

namespace lc::cli {

/// Parses "A,B,C" (numbers, optional spaces). False with *error on anything else.
bool parseNumberList(const std::string& text, std::vector<double>* out, std::string* error);

/// Parses a memory size: a number with an optional binary suffix K, M, G, T (also KiB, MB,
/// ..., case-insensitive; all powers of 1024): "512M", "1.5G", "8GiB", "1000000". False with
/// *error on anything else.
bool parseByteSize(const std::string& text, uint64_t* bytes, std::string* error);

/// Parses --t: one number >= 0 (a time in [0, T]; the caller checks T, which it knows). False
/// with *error, prefixed "--t: ", on anything else.
bool parseTimeOption(const std::string& text, double* t, std::string* error);

}  // namespace lc::cli
