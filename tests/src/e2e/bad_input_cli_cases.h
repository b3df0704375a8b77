#pragma once
// Bad command lines (exit 2), bad --set values, resource guards and runtime conditions
// (empty task, NaN while evaluating, starts far from every inside cell): located messages.
#include <string>
#include <vector>

#include "tests/src/e2e/bad_input_cases.h"

namespace lc::testing {

inline std::vector<std::string> decomposeWith(std::vector<std::string> extra) {
  std::vector<std::string> a = {"decompose", "{dir}/s.lc", "--quiet", "--out", "{dir}/out"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

inline std::vector<BadInputCase> setCases() {
  const auto checkSet = [](const char* set) {
    return std::vector<std::string>{"check", "{dir}/s.lc", "--set", set};
  };
  return {
      {.name = "set_not_a_number",
       .spec = kBaseSpec,
       .args = checkSet("n_d=abc"),
       .expect = {"--set:1:5: error: expected a number", "n_d=abc"}},
      {.name = "set_scalar_for_vector",
       .spec = kBaseSpec,
       .args = checkSet("goal=5"),
       .expect = {"--set:1:6: error: 'goal' is a vector of 3, but --set gives a scalar"}},
      {.name = "set_vector_wrong_length",
       .spec = kBaseSpec,
       .args = checkSet("goal=[1,2]"),
       .expect = {"--set:1:6: error: 'goal' is a vector of 3, but --set gives a vector of 2"}},
      {.name = "set_vector_for_scalar",
       .spec = kBaseSpec,
       .args = checkSet("n_d=[1,2]"),
       .expect = {"--set:1:5: error: 'n_d' is a scalar, but --set gives a vector of 2"}},
      {.name = "set_unknown_param",
       .spec = kBaseSpec,
       .args = checkSet("goall=[1,2,3]"),
       .expect = {"--set:1:1: error: unknown param 'goall'; did you mean 'goal'?"}},
      {.name = "set_without_equals",
       .spec = kBaseSpec,
       .args = checkSet("n_d"),
       .expect =
           {"--set:1:1: error: expected NAME=VALUE (e.g. --set n_d=14 or --set goal=[1,2,3])"}},
      {.name = "set_empty_value",
       .spec = kBaseSpec,
       .args = checkSet("n_d="),
       .expect = {"--set:1:5: error: expected a number"}},
      {.name = "set_infinite",
       .spec = kBaseSpec,
       .args = checkSet("n_d=1e999"),
       .expect = {"{dir}/s.lc:10:14: error: 'n_d' must be an integer from 1 to 100000 (cells per "
                  "360 deg), got inf"}},
      {.name = "set_nan",
       .spec = kBaseSpec,
       .args = checkSet("n_d=nan"),
       .expect = {"--set:1:5: error: expected a number", "n_d=nan"}},
      {.name = "set_unclosed_vector",
       .spec = kBaseSpec,
       .args = checkSet("goal=[1,2,3"),
       .expect = {"--set:1:12: error: expected ',' or ']' (to close '[' at column 6)"}},
      {.name = "set_let_not_param",
       .spec = kBaseSpec,
       .args = checkSet("prox=1"),
       .expect =
           {"--set:1:1: error: 'prox' is a let, not a param; only params can be set with --set"}},
      {.name = "set_negative_grid",
       .spec = kBaseSpec,
       .args = checkSet("n_d=-4"),
       .expect = {"{dir}/s.lc:10:14: error: 'n_d' must be an integer from 1 to 100000 (cells per "
                  "360 deg), got -4"}},
  };
}

inline std::vector<BadInputCase> optionCases() {
  return {
      {.name = "cli_threads_negative",
       .spec = kBaseSpec,
       .args = decomposeWith({"--threads", "-1"}),
       .exit_code = 2,
       .expect = {"--threads: '-1' is not a thread count (0 = all cores): give a whole number from "
                  "0 to 1024"}},
      {.name = "cli_threads_not_a_number",
       .spec = kBaseSpec,
       .args = decomposeWith({"--threads", "abc"}),
       .exit_code = 2,
       .expect = {"--threads: 'abc' is not a thread count (0 = all cores): give a whole number "
                  "from 0 to 1024"}},
      {.name = "cli_max_memory_unit",
       .spec = kBaseSpec,
       .args = decomposeWith({"--max-memory", "12Q"}),
       .exit_code = 2,
       .expect =
           {"lcrun: error: --max-memory: unknown unit in memory size '12Q' (use K, M, G or T)"}},
      {.name = "cli_max_memory_negative",
       .spec = kBaseSpec,
       .args = decomposeWith({"--max-memory", "-5G"}),
       .exit_code = 2,
       .expect = {"lcrun: error: --max-memory: '-5G' is not a memory size"}},
      {.name = "cli_time_limit_negative",
       .spec = kBaseSpec,
       .args = decomposeWith({"--time-limit", "-1"}),
       .exit_code = 2,
       .expect = {"--time-limit: '-1' is not a number of seconds >= 0"}},
      {.name = "cli_time_limit_not_a_number",
       .spec = kBaseSpec,
       .args = decomposeWith({"--time-limit", "soon"}),
       .exit_code = 2,
       .expect = {"--time-limit: 'soon' is not a number of seconds >= 0"}},
      {.name = "cli_containment_unknown",
       .spec = kBaseSpec,
       .args = decomposeWith({"--containment", "sloppy"}),
       .exit_code = 2,
       .expect = {"--containment: sloppy not in {fast,certified}"}},
      {.name = "cli_split_depth_huge",
       .spec = kBaseSpec,
       .args = decomposeWith({"--split-depth", "99"}),
       .exit_code = 2,
       .expect =
           {"--split-depth: '99' is not a bisection depth: give a whole number from 0 to 30"}},
      {.name = "cli_unknown_option",
       .spec = kBaseSpec,
       .args = decomposeWith({"--frobnicate"}),
       .exit_code = 2,
       .expect = {"The following argument was not expected: --frobnicate"}},
      {.name = "cli_missing_out",
       .spec = kBaseSpec,
       .args = {"decompose", "{dir}/s.lc"},
       .exit_code = 2,
       .expect = {"--out is required"}},
      {.name = "cli_missing_spec",
       .args = {"decompose", "--out", "{dir}/out"},
       .exit_code = 2,
       .expect = {"spec is required"}},
      {.name = "cli_unknown_command",
       .args = {"frobnicate", "x"},
       .exit_code = 2,
       .expect = {"The following argument was not expected: x"}},
      {.name = "cli_decompose_missing_spec_file",
       .args = decomposeWith({}),
       .expect = {"error: cannot read spec '{dir}/s.lc'"}},
      {.name = "cli_out_is_a_file",
       .spec = kBaseSpec,
       .files = {{"out", "x"}},
       .args = decomposeWith({}),
       .expect = {"lcrun: error: --out '{dir}/out' exists and is a file, not a folder"}},
      {.name = "cli_out_unwritable",
       .spec = kBaseSpec,
       .args = {"decompose", "{dir}/s.lc", "--quiet", "--out", "/proc/lcrun_out"},
       .expect = {"lcrun: error: cannot create the lock file '/proc/.lcrun_out.lcrun.lock' of "
                  "--out '/proc/lcrun_out': No such file or directory (lcrun writes next to its "
                  "output folder: the folder that holds it must be writable)"}},
      {.name = "cli_eval_at_wrong_length",
       .spec = kBaseSpec,
       .args = {"eval", "{dir}/s.lc", "--at", "1,2,3"},
       .exit_code = 2,
       .expect =
           {"lcrun: error: --at gives 3 values, but the spec has 2 task joints (shoulder, elbow)"}},
      {.name = "cli_eval_at_not_a_number",
       .spec = kBaseSpec,
       .args = {"eval", "{dir}/s.lc", "--at", "1,x"},
       .exit_code = 2,
       .expect = {"lcrun: error: --at: 'x' is not a number (in '1,x')"}},
      {.name = "cli_eval_at_empty_item",
       .spec = kBaseSpec,
       .args = {"eval", "{dir}/s.lc", "--at", "1,,2"},
       .exit_code = 2,
       .expect = {"lcrun: error: --at: empty value in list '1,,2'"}},
      {.name = "cli_eval_at_nan",
       .spec = kBaseSpec,
       .args = {"eval", "{dir}/s.lc", "--at", "nan,1"},
       .exit_code = 2,
       .expect = {"lcrun: error: --at: 'nan' is not a finite number"}},
      {.name = "cli_run_threads_abc",
       .spec = kBaseSpec,
       .args = {"{dir}/s.lc", "--threads", "abc", "--out", "{dir}/out"},
       .exit_code = 2,
       .expect = {"--threads: 'abc' is not a thread count (0 = all cores): give a whole number "
                  "from 0 to 1024"}},
      {.name = "cli_run_max_memory_unit",
       .spec = kBaseSpec,
       .args = {"{dir}/s.lc", "--max-memory", "1X", "--out", "{dir}/out"},
       .exit_code = 2,
       .expect =
           {"lcrun: error: --max-memory: unknown unit in memory size '1X' (use K, M, G or T)"}},
      {.name = "cli_command_typo",
       .spec = kBaseSpec,
       .args = {"chek", "{dir}/s.lc"},
       .exit_code = 2,
       .expect = {"lcrun: error: unknown command 'chek'; did you mean 'check'? (commands: run, "
                  "check, eval, decompose, recover, query, report; `lcrun help` describes them)"}},
      {.name = "cli_out_empty",
       .spec = kBaseSpec,
       .args = {"{dir}/s.lc", "--quiet", "--out", ""},
       .exit_code = 2,
       .expect = {"--out: '' names no folder: give one, e.g. out/run"}},
      {.name = "cli_out_dot_dot",
       .spec = kBaseSpec,
       .args = {"decompose", "{dir}/s.lc", "--quiet", "--out", ".."},
       .expect = {"lcrun: error: --out '..' names no folder of its own; lcrun replaces its output "
                  "folder as one unit: give one, e.g. out/run"}},
      {.name = "cli_out_name_too_long",
       .spec = kBaseSpec,
       .args = {"decompose", "{dir}/s.lc", "--quiet", "--out", "{dir}/" + std::string(256, 'a')},
       .expect = {"': the folder's name has 256 bytes, more than the 255 a file name may have"}},
      {.name = "cli_out_spec_directory_root",
       .spec = baseWith(13, "output { directory = \"/\" }"),
       .args = {"{dir}/s.lc", "--quiet"},
       .expect =
           {"lcrun: error: {dir}/s.lc:13:10: output directory '/' names no folder of its own"}},
      {.name = "cli_max_memory_zero",
       .spec = kBaseSpec,
       .args = {"{dir}/s.lc", "--max-memory", "0", "--out", "{dir}/out"},
       .exit_code = 2,
       .expect = {"lcrun: error: --max-memory: '0' is no memory budget: give a size of at least 1 "
                  "byte (e.g. 512M, 8G)"}},
      {.name = "cli_query_empty_t",
       .spec = kBaseSpec,
       .setup = {{"recover", "{dir}/s.lc", "--quiet", "--set", "n_d=8", "--out", "{dir}/out"}},
       .args = {"query", "{dir}/out", "--at", "10,20", "--t=", "--fault", "frozen(1)"},
       .exit_code = 2,
       .expect = {"lcrun: error: --t is empty: give it a value (--t=VALUE or --t VALUE)"}},
      {.name = "cli_recover_threads_negative",
       .spec = kBaseSpec,
       .args = {"recover", "{dir}/s.lc", "--threads", "-3", "--out", "{dir}/out"},
       .exit_code = 2,
       .expect = {"--threads: '-3' is not a thread count (0 = all cores): give a whole number from "
                  "0 to 1024"}},
  };
}

inline std::vector<BadInputCase> runtimeCases() {
  return {
      {.name = "guard_absurd_grid",
       .spec = kBaseSpec,
       .args = decomposeWith({"--set", "n_d=100000"}),
       .expect = {"lcrun: error: n_d = 100000 gives 8919669136 cells in the joint limits (94444 x "
                  "94444), more than the 4294967294 a cell id can address; lower n_d"}},
      {.name = "guard_tiny_budget",
       .spec = kBaseSpec,
       .args = decomposeWith({"--max-memory", "1K"}),
       .expect = {"lcrun: error: the decomposition at n_d = 12 needs about 142 KiB (100 cells (10 "
                  "x 10) x 19 bytes for the cell table"}},
      {.name = "guard_run_absurd_grid",
       .spec = kBaseSpec,
       .args = {"{dir}/s.lc", "--quiet", "--set", "n_d=20000", "--max-memory", "1G", "--out",
                "{dir}/out"},
       .expect = {"lcrun: error: the decomposition at n_d = 20000 needs about"}},
      {.name = "empty_task_run",
       .spec = baseWith(8, "  prox >= 5 + t"),
       .args = {"{dir}/s.lc", "--quiet", "--out", "{dir}/out"},
       .exit_code = 4,
       .expect = {"lcrun: error: no cell is inside the task; no fault tolerant path: the "
                  "decomposition's results are written (exit status 4)"}},
      {.name = "nan_while_evaluating",
       .spec = baseWith(8, "  sqrt(q[1] / 1deg - 100) >= t"),
       .args = {"eval", "{dir}/s.lc", "--at", "0,0"},
       .expect = {"lcrun: error: evaluation at q = (0, 0) deg gives a value that is not a finite "
                  "number at {dir}/s.lc:8:3: 'sqrt(q[1] / 1deg - 100)'"}},
      {.name = "log_of_negative_while_evaluating",
       .spec = baseWith(6, "let prox = log(q[2] / 1deg)"),
       .args = {"eval", "{dir}/s.lc", "--at", "0,-10"},
       .expect = {"{dir}/s.lc:6:12: 'log(q[2] / 1deg)'"}},
      {.name = "start_far_from_inside_cells",
       .spec = baseWith(8, "  sqrt(q[1] / 1deg - 100) >= t"),
       .args = {"{dir}/s.lc", "--quiet", "--out", "{dir}/out"},
       .exit_code = 4,
       .expect = {"lcrun: error: {dir}/s.lc:12:6: path 'ft' start is farther than snap_max from "
                  "every inside cell: 3.67 cell widths (snap_max = 2)"}},
      {.name = "start_snaps_with_warning",
       .spec = baseWith(8, "  prox >= t\n  q[1] <= 0deg"),
       .args = {"{dir}/s.lc", "--quiet", "--out", "{dir}/out"},
       .exit_code = 0,
       .expect = {"lcrun: warning: path 'ft' start lies in no inside cell; snapped to the nearest "
                  "inside cell"}},
      {.name = "empty_task_decompose",
       .spec = baseWith(8, "  prox >= 5 + t"),
       .args = {"decompose", "{dir}/s.lc", "--out", "{dir}/out"},
       .exit_code = 0,
       .expect = {"100 cells in the limits: 0 inside, 100 outside, 0 mixed, 0 unknown"}},
      {.name = "time_limit_decompose",
       .args = {"decompose", "{src}/specs/puma560.lc", "--set", "n_d=14", "--quiet", "--time-limit",
                "0.2", "--out", "{dir}/out"},
       .exit_code = 124,
       .expect = {"lcrun: error: time limit reached during decomposition; nothing was written"}},
      {.name = "guard_memory_figures",
       .spec = kBaseSpec,
       .args = decomposeWith({"--set", "n_d=20000", "--max-memory", "1G"}),
       .expect = {"lcrun: error: the decomposition at n_d = 20000 needs about"}},
  };
}

inline std::vector<BadInputCase> cliCases() {
  std::vector<BadInputCase> all = setCases();
  for (const auto& more : {optionCases(), runtimeCases()})
    all.insert(all.end(), more.begin(), more.end());
  return all;
}

}  // namespace lc::testing
