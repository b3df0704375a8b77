// lcrun eval SPEC --at A,B,... [--t T] [--set k=v]...: evaluate a compiled spec at one
// configuration (degrees, one value per task joint; a time-extended spec also at a time) and
// print one JSON object.

#include <iostream>
#include <nlohmann/json.hpp>

#include "src/cli/cli_values.h"
#include "src/cli/commands.h"
#include "src/pipeline/compile_spec.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/terminal.h"
#include "src/report/spec_eval.h"

namespace lc::cli {
namespace {

int evaluate(const runtime::CompiledSpec& spec, const std::vector<double>& q_deg,
             std::optional<double> t) {
  nlohmann::ordered_json j;
  std::string error;
  if (!evalSpecAt(spec, q_deg, t, &j, &error)) {
    printError(error);
    return kExitSpecError;
  }
  std::cout << j.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

int runEval(const EvalArgs& args) {
  std::vector<double> q_deg;
  std::string error;
  if (!parseNumberList(args.at, &q_deg, &error)) {
    printError("--at: " + error);
    return kExitUsageError;
  }
  std::optional<double> t;
  if (args.t) {
    t = 0.0;
    if (!parseTimeOption(*args.t, &*t, &error)) {
      printError(error);
      return kExitUsageError;
    }
  }
  const lang::CompileResult result =
      compileAndReport(args.spec, args.sets, nullptr, 0, args.robot_root);
  if (!result.ok()) return kExitSpecError;
  const runtime::CompiledSpec& spec = result.spec;
  if (const std::string e = jointCountError(spec, q_deg.size()); !e.empty()) {
    printError("--at gives " + e);
    return kExitUsageError;
  }
  if (const std::string e = timeError(spec, t); !e.empty()) {
    printError("--t: " + e);
    return kExitUsageError;
  }
  return evaluate(spec, q_deg, t);
}

}  // namespace lc::cli
