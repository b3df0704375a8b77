#pragma once
// Values typed on the command line: number lists (--at), memory sizes (--max-memory), and the
// CLI11 checks for seconds and whole numbers, each saying what it wanted.

#include <CLI/CLI.hpp>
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

/// Default --max-memory: min(physical RAM / 2, 8 GiB).
uint64_t defaultMaxMemory();

/// Check for --time-limit: a finite number of seconds >= 0. Says "--time-limit: 'soon' is not
/// a number of seconds >= 0" (CLI::NonNegativeNumber prints its range as a 309-digit number).
CLI::Validator secondsValidator();
/// A whole number in [lo, hi]; the message names what it is ("a thread count (0 = all cores)").
CLI::Validator wholeNumberValidator(long lo, long hi, const std::string& meaning);
/// A finite number in (0, hi]; the message names what it is ("a sample rate in Hz"); `type`
/// is the help's placeholder ("HZ").
CLI::Validator positiveNumberValidator(double hi, const std::string& meaning,
                                       const std::string& type);

}  // namespace lc::cli
