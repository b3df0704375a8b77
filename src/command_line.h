#pragma once
// The lcrun command line: reads argv, runs the subcommand it names (src/commands.h) and returns
// the exit code (src/exit_codes.h).

namespace lc::cli {

int runCommandLine(int argc, char** argv);

}  // namespace lc::cli
