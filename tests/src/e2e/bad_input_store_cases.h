#pragma once
// Stored recovery files (lcrun query): missing, truncated, corrupted, foreign, from another
// spec; bad query arguments.
#include <string>
#include <vector>

#include "tests/src/e2e/bad_input_cases.h"

namespace lc::testing {

inline std::vector<BadInputCase> storeCases() {
  const std::vector<std::vector<std::string>> recover = {
      {"recover", "{dir}/s.lc", "--quiet", "--set", "n_d=8", "--out", "{dir}/out"}};
  const auto query = [](std::vector<std::string> extra) {
    std::vector<std::string> a = {"query", "{dir}/out", "--at", "10,20", "--fault", "frozen(1)"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const char* file = "out/recovery.lcrec";
  return {
      {.name = "store_missing",
       .args = query({}),
       .expect =
           {"lcrun: error: cannot read '{dir}/out/recovery.lcrec': No such file or directory"}},
      {.name = "store_empty",
       .spec = kBaseSpec,
       .setup = recover,
       .edits = {{file, replaceWith("")}},
       .args = query({}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' is not an lcrun recovery file (bad magic)"}},
      {.name = "store_not_ours",
       .spec = kBaseSpec,
       .setup = recover,
       .edits = {{file, replaceWith("id,x1,x2\n0,1,2\n")}},
       .args = query({}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' is not an lcrun recovery file (bad magic)"}},
      {.name = "store_truncated_header",
       .spec = kBaseSpec,
       .setup = recover,
       .edits = {{file, truncateTo(0.01)}},
       .args = query({}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' is not an lcrun recovery file (bad magic)"}},
      {.name = "store_truncated_half",
       .spec = kBaseSpec,
       .setup = recover,
       .edits = {{file, truncateTo(0.5)}},
       .args = query({}),
       .expect = {"lcrun: error: '{dir}/out/recovery.lcrec' is truncated: expected 486 bytes, "
                  "found 243"}},
      {.name = "store_corrupted_middle",
       .spec = kBaseSpec,
       .setup = recover,
       .edits = {{file, flipByte(0.5)}},
       .args = query({}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' checksum mismatch: the file is corrupted"}},
      {.name = "store_corrupted_end",
       .spec = kBaseSpec,
       .setup = recover,
       .edits = {{file, flipByte(1.0)}},
       .args = query({}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' checksum mismatch: the file is corrupted"}},
      {.name = "store_corrupted_magic",
       .spec = kBaseSpec,
       .setup = recover,
       .edits = {{file, flipByte(0.0)}},
       .args = query({}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' is not an lcrun recovery file (bad magic)"}},
      {.name = "store_other_spec",
       .spec = kBaseSpec,
       .files = {{"t.lc", baseWith(3, "param goal = [1000, 500, 0]")}},
       .setup = recover,
       .args = query({"--spec", "{dir}/t.lc"}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' was written for another spec (hash 0x"}},
      {.name = "store_other_set",
       .spec = kBaseSpec,
       .setup = recover,
       .args = query({"--spec", "{dir}/s.lc", "--set", "n_d=10"}),
       .expect =
           {"lcrun: error: '{dir}/out/recovery.lcrec' was written for another spec (hash 0x"}},
      {.name = "query_unknown_fault",
       .spec = kBaseSpec,
       .setup = recover,
       .args = {"query", "{dir}/out", "--at", "10,20", "--fault", "frozen(3)"},
       .expect = {"lcrun: error: unknown fault 'frozen(3)'; did you mean 'frozen(1)'? (faults in "
                  "this file: frozen(1) frozen(2))"}},
      {.name = "query_at_wrong_length",
       .spec = kBaseSpec,
       .setup = recover,
       .args = {"query", "{dir}/out", "--at", "10", "--fault", "frozen(1)"},
       .exit_code = 2,
       .expect = {"lcrun: error: --at gives 1 value; the spec has 2 task joints (one angle per "
                  "joint, in degrees: --at A,B,...)"}},
      {.name = "query_at_outside_lattice",
       .spec = kBaseSpec,
       .setup = recover,
       .args = {"query", "{dir}/out", "--at", "10,179", "--fault", "frozen(1)"},
       .expect = {"lcrun: error: the point (10, 179) deg lies in no cell of the lattice: joint 2 "
                  "at 179 deg is outside the cells' range [-135, 135] deg"}},
      {.name = "query_at_not_a_number",
       .spec = kBaseSpec,
       .setup = recover,
       .args = {"query", "{dir}/out", "--at", "10,east", "--fault", "frozen(1)"},
       .exit_code = 2,
       .expect = {"lcrun: error: --at: 'east' is not a number (in '10,east')"}},
  };
}

}  // namespace lc::testing
