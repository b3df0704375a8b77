// lcrun: the least-constraint task interpreter.
//
//   parse -> compile to tape      lang/         (lcrun check, lcrun eval)
//   decompose                     runtime/      (lcrun decompose)
//   faults / recovery             runtime/      (lcrun recover, lcrun query)
//   perf / paths -> report        runtime/, src/ (lcrun SPEC: the whole pipeline)
//
// Under an MPI launcher (mpirun -n K lcrun SPEC) every rank runs this main; the decomposition
// is shared among them and rank 0 reports (src/mpi/mpi_job.h, docs/scaling.md).

#include "src/cli/command_line.h"
#include "src/pipeline/job.h"
#ifdef LC_HAVE_MPI
#include "src/mpi/mpi_job.h"
#endif

// The command line and its subcommands: src/cli/command_line.cc; each subcommand:
// src/cmd_<name>.cc.
int main(int argc, char** argv) {
#ifdef LC_HAVE_MPI
  if (lc::cli::launchedByMpiLauncher()) {
    lc::cli::MpiJob job(&argc, &argv);
    lc::cli::setCurrentJob(&job);
    const int code = lc::cli::runCommandLine(argc, argv);
    lc::cli::setCurrentJob(nullptr);
    return code;  // every rank exits with its own code; ~MpiJob calls MPI_Finalize first
  }
#endif
  return lc::cli::runCommandLine(argc, argv);
}
