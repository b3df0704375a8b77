#pragma once
// Helpers for the compiler tests: compile spec text (robot paths resolve against specs/), list
// the diagnostics as "line:col: message", and evaluate named tape outputs at a configuration
// given in degrees.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/eval/tape_eval.h"

namespace lc::lang::testing {

inline const std::string kPumaHeader =
    "robot puma = \"robots/puma560.yaml\"\n"
    "joints 1..5\n";

inline CompileResult compile(const std::string& text, std::vector<std::string> sets = {}) {
  CompileOptions options;
  for (std::string& s : sets) options.overrides.push_back({std::move(s)});
  return compileSpecText(std::string(LC_SOURCE_DIR) + "/specs/test_spec.lc", text, options);
}

/// "line:col: message" (errors and warnings; notes as "  note line:col: message").
inline std::vector<std::string> messages(const CompileResult& r) {
  std::vector<std::string> out;
  for (const Diagnostic& d : r.diags.all()) {
    std::string where;
    if (d.file) {
      const LineCol lc = d.file->lineCol(d.range.begin);
      where = std::to_string(lc.line) + ":" + std::to_string(lc.col) + ": ";
    }
    out.push_back(where + d.message);
    for (const Note& n : d.notes) {
      std::string nw;
      if (n.file) {
        const LineCol lc = n.file->lineCol(n.range.begin);
        nw = std::to_string(lc.line) + ":" + std::to_string(lc.col) + ": ";
      }
      out.push_back("  note " + nw + n.message);
    }
  }
  return out;
}

inline std::string joined(const CompileResult& r) {
  std::string s;
  for (const std::string& m : messages(r)) s += m + "\n";
  return s;
}

/// The first error message (without location), "" if none.
inline std::string firstError(const CompileResult& r) {
  for (const Diagnostic& d : r.diags.all()) {
    if (d.severity == Severity::kError) return d.message;
  }
  return "";
}

inline std::vector<double> radians(const std::vector<double>& deg) {
  std::vector<double> q;
  for (double d : deg) q.push_back(d * std::numbers::pi / 180.0);
  return q;
}

/// Value of the tape output `name` at q (degrees).
inline double evalOutput(const CompileResult& r, const std::string& name,
                         const std::vector<double>& q_deg) {
  const runtime::Tape& tape = r.spec.tape;
  const int index = tape.outputIndex(name);
  EXPECT_GE(index, 0) << "no output " << name;
  if (index < 0) return std::nan("");
  std::vector<double> out(tape.outputs.size());
  runtime::ValueEvaluator ev(tape);
  const std::vector<double> q = radians(q_deg);
  ev.eval(q, out);
  return out[static_cast<std::size_t>(index)];
}

}  // namespace lc::lang::testing
