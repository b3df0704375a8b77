#pragma once
// The lcrun subcommands, one file each (src/cmd_<name>.cc): what a command does once its command
// line is read. Each returns the process's exit code (src/pipeline/exit_codes.h).
// src/cli/command_line.cc registers their options (the one file that sees CLI11, whose header-only
// library costs seconds of compile time in every file that includes it).

#include <optional>
#include <string>
#include <vector>

#include "src/pipeline/pipeline_args.h"

namespace lc::cli {

/// lcrun check SPEC [--set k=v]... [--dump-tape]
struct CheckArgs {
  std::string spec;
  std::vector<std::string> sets;
  std::string robot_root;  ///< --robot-root DIR
  bool dump_tape = false;
};
int runCheck(const CheckArgs& args);  // cmd_check.cc

/// lcrun eval SPEC --at A,B,... [--set k=v]...
struct EvalArgs {
  std::string spec;
  std::string at;
  std::optional<std::string> t;  ///< --t: the time (time-extended specs)
  std::vector<std::string> sets;
  std::string robot_root;  ///< --robot-root DIR
};
int runEval(const EvalArgs& args);  // cmd_eval.cc

int runDecompose(const PipelineArgs& args);  // cmd_decompose.cc
int runRecover(const PipelineArgs& args);    // cmd_recover.cc
int runAll(const PipelineArgs& args);        // cmd_run.cc: the whole pipeline

/// lcrun query OUTDIR --at A,B,... [--fault NAME] [--t T] [--spec SPEC [--set k=v]...] [--pretty]
///                    [--trajectory FILE [--max-speed DEG] [--trajectory-rate HZ]]
struct QueryArgs {
  std::string out_dir;
  std::string at;
  std::string fault;             ///< "": the cell's status only (verdict, L_w, worst fault)
  std::optional<std::string> t;  ///< --t: the query's time (time-extended files)
  std::string spec;
  std::vector<std::string> sets;
  std::string robot_root;  ///< --robot-root DIR (with --spec)
  std::string trajectory;  ///< --trajectory FILE: the recovery motion as a timed trajectory
  double max_speed = 0;    ///< --max-speed DEG (per second); 0: the run's or the default
  double rate = 0;         ///< --trajectory-rate HZ; 0: the run's or the default
  bool pretty = false;     ///< --pretty: indented JSON (default: one line)
};
int runQuery(const QueryArgs& args);  // cmd_query.cc

/// lcrun report OUTDIR [--spec SPEC [--set k=v]...] [--output FILE]
struct ReportArgs {
  std::string out_dir;
  std::string spec;  ///< "": results.json's spec path, with the run's overrides
  std::vector<std::string> sets;
  std::string robot_root;  ///< --robot-root DIR
  std::string output;      ///< "": OUTDIR/report.html
};
int runReport(const ReportArgs& args);  // cmd_report.cc

}  // namespace lc::cli
