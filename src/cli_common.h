#pragma once
// Pieces every lcrun command shares: exit codes, compiling a spec with --set overrides and
// printing its diagnostics, parsing "--at A,B,C" lists, Ctrl-C, terminal progress.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/exec/run_control.h"

namespace lc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitSpecError = 1;   ///< bad spec, YAML, data file, or a failed stage
inline constexpr int kExitUsageError = 2;  ///< bad command line

/// Exit status for a failed stage: 130 when cancelled (Ctrl-C), else kExitSpecError.
int stageExitCode(const runtime::StageResult& r);

/// Answers a max_over_q / min_over_q param with runtime::findExtremum over the joint limits.
lang::ExtremumAnswer solveExtremum(const lang::ExtremumRequest& request);

/// Compiles the spec with the given --set texts (extremum params answered by solveExtremum);
/// prints diagnostics (clang style, colour on a terminal) to stderr. Returns the result; check
/// result.ok().
lang::CompileResult compileAndReport(const std::string& spec_path,
                                     const std::vector<std::string>& sets);

/// Parses "A,B,C" (numbers, optional spaces). False with *error on anything else.
bool parseNumberList(const std::string& text, std::vector<double>* out, std::string* error);

/// Prints "lcrun: error: <message>" to stderr.
void printError(const std::string& message);
void printWarning(const std::string& message);

/// Installs SIGINT/SIGTERM handlers that set the returned flag (first signal), so stages stop
/// cleanly; a second signal exits immediately after removing temporaries.
const std::atomic<bool>* installInterruptHandler();

/// A RunControl with the given threads (0 = all cores), Ctrl-C flag, optional time limit in
/// seconds (<= 0: none) and a progress bar on stderr when it is a terminal and !quiet.
runtime::RunControl makeRunControl(int threads, double time_limit_s, bool quiet);

/// Parses a memory size: a number with an optional binary suffix K, M, G, T (also KiB, MB,
/// ..., case-insensitive; all powers of 1024): "512M", "1.5G", "8GiB", "1000000". False with
/// *error on anything else.
bool parseByteSize(const std::string& text, uint64_t* bytes, std::string* error);

/// Default --max-memory: min(physical RAM / 2, 8 GiB).
uint64_t defaultMaxMemory();

/// Number of hardware threads (>= 1).
int hardwareThreads();

}  // namespace lc::cli
