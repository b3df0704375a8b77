#pragma once
// What lcrun shows and hears on the terminal: error and warning lines, Ctrl-C / SIGTERM, the
// progress bar, and the RunControl that carries threads, the stop flag and the deadline to
// every stage.

#include <atomic>
#include <string>

#include "runtime/exec/run_control.h"

namespace lc::cli {

/// Prints "lcrun: error: <message>" / "lcrun: warning: <message>" to stderr.
void printError(const std::string& message);
void printWarning(const std::string& message);

/// Installs SIGINT/SIGTERM handlers that set the returned flag (first signal), so stages stop
/// cleanly; a second signal exits immediately.
const std::atomic<bool>* installInterruptHandler();

/// Number of hardware threads (>= 1).
int hardwareThreads();

/// Sets rc's deadline time_limit_s seconds from now (<= 0, or beyond ten years: none).
void applyTimeLimit(runtime::RunControl* rc, double time_limit_s);

/// A RunControl with the given threads (0 = all cores), the Ctrl-C/SIGTERM flag, an optional
/// time limit in seconds (<= 0: none; limits beyond ten years mean none) and a progress bar on
/// stderr when it is a terminal and !quiet.
runtime::RunControl makeRunControl(int threads, double time_limit_s, bool quiet,
                                   bool force_progress = false);

}  // namespace lc::cli
