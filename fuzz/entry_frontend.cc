#include <algorithm>
#include <string>
#include <vector>

#include "fuzz/fuzz_bytes.h"
#include "fuzz/fuzz_entries.h"
#include "lang/compiler.h"
#include "runtime/eval/tape_eval.h"

#ifndef LC_SOURCE_DIR
#error "LC_SOURCE_DIR must name the repository (robot YAMLs for the front-end target)"
#endif

namespace lc::fuzz {

namespace {

/// Runs the evaluators once on a compiled tape: at the centre of the joint limits (value and
/// gradient of every output) and over the whole limit box (natural and mean-value forms).
/// Non-finite results are fine (they are reported, not crashes); reading out of bounds is not.
void exerciseTape(const runtime::CompiledSpec& spec) {
  const runtime::Tape& tape = spec.tape;
  if (tape.n_vars != spec.joints.size() || tape.outputs.empty()) return;
  std::vector<double> x(tape.n_vars), out(tape.outputs.size()), grad(tape.n_vars);
  std::vector<runtime::Interval> box(tape.n_vars), iout(tape.outputs.size());
  for (std::size_t j = 0; j < spec.joints.size(); ++j) {
    x[j] = 0.5 * (spec.joints[j].lo + spec.joints[j].hi);
    box[j] = runtime::Interval(std::min(spec.joints[j].lo, spec.joints[j].hi),
                               std::max(spec.joints[j].lo, spec.joints[j].hi));
  }
  runtime::ValueEvaluator value(tape);
  (void)value.eval(x, out);
  runtime::GradientEvaluator gradient(tape);
  runtime::IntervalEvaluator interval(tape);
  (void)interval.eval(box, iout);
  for (uint32_t k = 0; k < tape.outputs.size(); ++k) {
    double v = 0;
    (void)gradient.eval(x, k, &v, grad);
    (void)interval.meanValue(box, k);
  }
  (void)tape.dump();
}

}  // namespace

int frontendOneInput(const uint8_t* data, std::size_t size) {
  const std::string all = fuzzBytes(data, size);
  const std::size_t nul = all.find('\0');
  lang::CompileOptions options;
  if (nul != std::string::npos) {
    std::size_t pos = nul + 1;
    while (pos <= all.size()) {
      const std::size_t next = std::min(all.find('\0', pos), all.size());
      options.overrides.push_back({all.substr(pos, next - pos)});
      pos = next + 1;
    }
  }
  // max_over_q / min_over_q params: a stand-in answer exercises the compile loop without the
  // optimiser's cost (runtime/optim/extremum.h has its own tests).
  options.extremum = [](const lang::ExtremumRequest& r) {
    lang::ExtremumAnswer a;
    a.ok = r.tape.outputs.size() == 1;
    a.error = "no output";
    a.value = a.bound = 1.0;
    a.at = r.lo;
    return a;
  };
  const std::string text = all.substr(0, nul);
  const lang::CompileResult result =
      lang::compileSpecText(std::string(LC_SOURCE_DIR) + "/specs/fuzz.lc", text, options);
  (void)lang::renderAll(result.diags);
  if (result.ok()) exerciseTape(result.spec);
  return 0;
}

}  // namespace lc::fuzz
