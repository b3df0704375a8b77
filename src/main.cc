// lcrun: the least-constraint task interpreter.
//
//   parse -> compile to tape      lang/         (lcrun check, lcrun eval)
//   decompose                     runtime/      (lcrun decompose)
//   faults / recovery             runtime/      (lcrun recover, lcrun query)
//   perf / paths -> report        runtime/, src/ (lcrun SPEC: the whole pipeline)

#include "src/command_line.h"

// The command line and its subcommands: src/command_line.cc; each subcommand: src/cmd_<name>.cc.
int main(int argc, char** argv) { return lc::cli::runCommandLine(argc, argv); }
