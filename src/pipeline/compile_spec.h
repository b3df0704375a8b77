#pragma once
// Compiling a spec as every lcrun command does: --set overrides, max_over_q / min_over_q params
// answered by runtime::findExtremum (the front end never solves), diagnostics printed clang
// style (colour on a terminal).

#include <cstdint>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/exec/run_control.h"

namespace lc::cli {

/// Compiles the spec with the given --set texts and prints its diagnostics to stderr. With a
/// control, a max_over_q computation stops when it asks to (Ctrl-C, --time-limit): the result
/// then has errors and control->stopRequested() tells why (no diagnostics are printed for a
/// stopped compile). The same control stops the parse and the lowering (lang/compile_guard.h),
/// and so does `max_memory_bytes` (0: none) once what the compile adds to the process's
/// resident memory (with a file about to be read: and its size) would pass it: then a located
/// error says so. A non-empty `robot_root` confines the robot path (--robot-root,
/// lang::CompileOptions::robot_root). Check result.ok().
lang::CompileResult compileAndReport(const std::string& spec_path,
                                     const std::vector<std::string>& sets,
                                     const runtime::RunControl* control = nullptr,
                                     uint64_t max_memory_bytes = 0,
                                     const std::string& robot_root = "");

/// The same compile without printing anything (the Python module raises the rendered
/// diagnostics, lang::renderAll, as its exception's message).
lang::CompileResult compileSpec(const std::string& spec_path, const std::vector<std::string>& sets,
                                const runtime::RunControl* control = nullptr,
                                uint64_t max_memory_bytes = 0, const std::string& robot_root = "");

}  // namespace lc::cli
