// lcrun: the least-constraint task interpreter.
//
//   parse -> compile to tape      lang/         (lcrun check, lcrun eval)
//   decompose                     runtime/      (lcrun decompose)
//   faults / recovery             runtime/      (lcrun recover, lcrun query)
//   perf / paths -> report        runtime/, src/ (lcrun SPEC: the whole pipeline)

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "src/atomic_file.h"
#include "src/commands.h"
#include "src/exit_codes.h"
#include "src/terminal.h"

int main(int argc, char** argv) {
  CLI::App app{"lcrun: interpreter for least-constraint (LC) task specs "
               "(Ralph & Pai, Computing Fault Tolerant Motions for a Robot Manipulator)",
               "lcrun"};
  app.require_subcommand(1, 1);
  app.footer(std::string("\n`lcrun SPEC [options]` is short for `lcrun run SPEC [options]`.\n") +
             lc::cli::kExitStatusHelp);
  int exit_code = lc::cli::kExitOk;
  lc::cli::addRunCommand(app, &exit_code);
  lc::cli::addCheckCommand(app, &exit_code);
  lc::cli::addEvalCommand(app, &exit_code);
  lc::cli::addDecomposeCommand(app, &exit_code);
  lc::cli::addRecoverCommand(app, &exit_code);
  lc::cli::addQueryCommand(app, &exit_code);

  // `lcrun SPEC ...` means `lcrun run SPEC ...`.
  std::vector<std::string> args(argv + 1, argv + argc);
  // (CLI11 2.1 has no get_subcommand_no_throw: look the name up with check_name.)
  const auto is_command = [&](const std::string& name) {
    return !app.get_subcommands([&](const CLI::App* s) { return s->check_name(name); }).empty();
  };
  if (!args.empty() && !args[0].empty() && args[0][0] != '-' && !is_command(args[0])) {
    args.insert(args.begin(), "run");
  }
  std::reverse(args.begin(), args.end());  // CLI11 takes the reversed vector form
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : lc::cli::kExitUsageError;
  } catch (const std::bad_alloc&) {
    lc::cli::removeTemporaries();
    lc::cli::printError("out of memory");
    return lc::cli::kExitSpecError;
  } catch (const std::exception& e) {
    lc::cli::removeTemporaries();
    lc::cli::printError(std::string("internal error: ") + e.what());
    return lc::cli::kExitInternal;
  }
  return exit_code;
}
