#pragma once
// The lcrun command line: reads argv, runs the subcommand it names (src/cli/commands.h) and returns
// the exit code (src/pipeline/exit_codes.h).

namespace lc::cli {

int runCommandLine(int argc, char** argv);

}  // namespace lc::cli
