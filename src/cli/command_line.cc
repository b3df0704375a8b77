// The lcrun command line (CLI11): every subcommand's options, and the run function each calls
// (src/cli/commands.h). The only file that includes CLI11: its header-only library is slow to
// compile in every file that includes it.

#include "src/cli/command_line.h"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "ir/check.h"
#include "lang/diagnostics.h"
#include "src/cli/commands.h"
#include "src/cli/decompose_options.h"
#include "src/io/atomic_file.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/run_checkpoint.h"
#include "src/pipeline/terminal.h"

namespace lc::cli {
namespace {

// Checks of single option values, each saying what it wanted.

/// A whole number in [lo, hi]; the message names what it is ("a thread count (0 = all cores)").
CLI::Validator wholeNumberValidator(long lo, long hi, const std::string& meaning) {
  return CLI::Validator(
      [lo, hi, meaning](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
          return "'" + text + "' is not " + meaning + ": give a whole number from " +
                 std::to_string(lo) + " to " + std::to_string(hi);
        }
        return "";
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

/// --time-limit: a finite number of seconds >= 0. Says "--time-limit: 'soon' is not a number of
/// seconds >= 0" (CLI::NonNegativeNumber prints its range as a 309-digit number).
CLI::Validator secondsValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0) {
          return "'" + text + "' is not a number of seconds >= 0";
        }
        return "";
      },
      "SECONDS");
}

/// A finite number in (0, hi]; the message names what it is ("a sample rate in Hz"); `type` is
/// the help's placeholder ("HZ").
CLI::Validator positiveNumberValidator(double hi, const std::string& meaning,
                                       const std::string& type) {
  return CLI::Validator(
      [hi, meaning](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || !(v > 0) || v > hi) {
          return "'" + text + "' is not " + meaning +
                 ": give a number > 0 and <= " + fmt::format("{}", hi);
        }
        return "";
      },
      type);
}

/// --robot-root DIR, on every command that compiles a spec.
void addRobotRootOption(CLI::App* sub, std::string* robot_root) {
  sub->add_option("--robot-root", *robot_root,
                  "refuse a robot file whose path resolves (symlinks followed) outside DIR "
                  "(for specs from others; docs/language.md)")
      ->type_name("DIR");
}

/// --out DIR: not empty (an empty name would silently mean the default folder).
CLI::Validator folderValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!text.empty()) return "";
        return "'' names no folder: give one, e.g. out/run";
      },
      "DIR");
}

void addDecomposeOptions(CLI::App* sub, DecomposeCliOptions* opts) {
  sub->add_option("--containment", opts->containment,
                  "cell containment: certified (inside only when proved by interval arithmetic; "
                  "the default) or fast (NLopt local maxima as evidence)")
      ->check(CLI::IsMember({"fast", "certified"}));
  sub->add_option("--split-depth", opts->split_depth,
                  "certified mode: bisection depth for undecided cells (default: the spec's, 8)")
      ->check(wholeNumberValidator(0, 30, "a bisection depth"));
  sub->add_option("--max-memory", opts->max_memory,
                  "the run's memory budget: the compile stops when the process holds more, and "
                  "each stage refuses to start when it would need more "
                  "(e.g. 512M, 8G; default min(RAM/2, 8G))");
}

/// A decomposing command's options: the typed ones bound directly, the text ones kept until
/// the command runs (typedArgs).
struct PipelineCli {
  PipelineArgs args;
  DecomposeCliOptions decomp;
  std::string slice_joints;
};

/// Runs `command` on the typed arguments; a bad option value is a usage error.
int runTyped(const PipelineCli& cli, int (*command)(const PipelineArgs&)) {
  PipelineArgs args = cli.args;
  std::string error;
  if (!decomposeRequest(cli.decomp, &args.decomp, &error)) {
    printError(error);
    return kExitUsageError;
  }
  args.slice_joints = sliceJointWords(cli.slice_joints);
  return command(args);
}

/// SPEC, --set, --threads, --time-limit, --quiet, --out (help: out_help) and the decomposition's
/// options. With out_required = false an empty --out means "out/<spec name>" (lcrun run).
void addPipelineArgs(CLI::App* sub, PipelineCli* cli, const char* out_help,
                     bool out_required = true) {
  PipelineArgs* args = &cli->args;
  sub->add_option("spec", args->spec, "the .lc spec file")->required();
  sub->add_option("--set", args->sets, "override a param: --set n_d=14 (repeatable)");
  addRobotRootOption(sub, &args->robot_root);
  sub->add_option("--threads", args->threads, "worker threads (default: all cores)")
      ->check(wholeNumberValidator(0, 1024, "a thread count (0 = all cores)"));
  sub->add_option("--time-limit", args->time_limit,
                  "stop (writing nothing, exit 124) after S seconds, the compile included")
      ->check(secondsValidator());
  sub->add_flag("--quiet", args->quiet, "no progress bar or summary");
  sub->add_flag("--progress", args->progress,
                "show the progress bar even when stderr is not a terminal (under mpirun)");
  sub->add_option("--out", args->out, out_help)->required(out_required)->check(folderValidator());
  sub->add_option("--checkpoint", args->checkpoint,
                  "keep finished work in DIR as the run goes, to --resume it after a kill "
                  "(docs/scaling.md)");
  sub->add_flag("--resume", args->resume,
                "continue the checkpoint in --checkpoint DIR; the outputs are those of an "
                "uninterrupted run");
  addDecomposeOptions(sub, &cli->decomp);
}

void addRunCommand(CLI::App& app, int* exit_code) {
  auto cli = std::make_shared<PipelineCli>();
  PipelineArgs* args = &cli->args;
  auto* sub = app.add_subcommand(
      "run",
      "the whole pipeline: decompose, recover, fault tolerant path vs joint-interpolated "
      "baseline; writes out/<spec name>/ (or --out)");
  addPipelineArgs(sub, cli.get(), "output folder (default: out/<spec name>)", false);
  sub->add_flag("--export-cells", args->export_cells, "also write cells.csv (one row per cell)");
  sub->add_flag("--no-report", args->no_report,
                "no report.html (the interactive page of the run; docs/outputs.md)");
  sub->add_option("--trajectory-rate", args->trajectory_rate,
                  "samples per second of ft_trajectory.csv/.json (default: the path's "
                  "sample_rate, else 10; docs/trajectories.md)")
      ->check(positiveNumberValidator(1000, "a sample rate in Hz", "HZ"));
  sub->add_option("--slice-joints", cli->slice_joints,
                  "the two joints slice.svg spans, J1,J2: robot joint numbers as in the spec's "
                  "`joints` or joint names (default: where L_w varies most)")
      ->type_name("J1,J2");
  sub->callback([cli, exit_code] { *exit_code = runTyped(*cli, runAll); });
}

void addCheckCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand(
      "check", "Compile a spec: print its mistakes (exit 1) or a short summary (exit 0)");
  auto args = std::make_shared<CheckArgs>();
  sub->add_option("spec", args->spec, "The .lc task spec")->required();
  sub->add_option("--set", args->sets,
                  "Override a param: NAME=VALUE, e.g. n_d=14, goal=[1,2,3], x=30deg "
                  "(repeatable)");
  addRobotRootOption(sub, &args->robot_root);
  sub->add_flag("--dump-tape", args->dump_tape,
                "Also print the compiled tape (one instruction per line) and the perf tape");
  sub->callback([args, exit_code] { *exit_code = runCheck(*args); });
}

void addEvalCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand(
      "eval",
      "Evaluate a spec at one configuration (and time) and print one JSON object: q_deg, "
      "t, position (mm), util, phi, in_limits, in_fct, grad_util (per degree), literals");
  auto args = std::make_shared<EvalArgs>();
  sub->add_option("spec", args->spec, "The .lc task spec")->required();
  sub->add_option("--at", args->at,
                  "The configuration: one angle in degrees per task joint, comma-separated "
                  "(e.g. --at=-171,-171,27,153,-27)")
      ->required();
  sub->add_option("--t", args->t,
                  "The time in [0, T] (time-extended specs only; default 0, said in the "
                  "answer)");
  sub->add_option("--set", args->sets, "Override a param: NAME=VALUE (repeatable)");
  addRobotRootOption(sub, &args->robot_root);
  sub->callback([args, exit_code] { *exit_code = runEval(*args); });
}

void addDecomposeCommand(CLI::App& app, int* exit_code) {
  auto cli = std::make_shared<PipelineCli>();
  auto* sub = app.add_subcommand(
      "decompose", "decompose joint space into cells: containment verdicts and utility bounds");
  addPipelineArgs(sub, cli.get(), "output folder for cells.csv and results.json");
  sub->callback([cli, exit_code] { *exit_code = runTyped(*cli, runDecompose); });
}

void addRecoverCommand(CLI::App& app, int* exit_code) {
  auto cli = std::make_shared<PipelineCli>();
  auto* sub = app.add_subcommand(
      "recover", "decompose, then recovery motions and longevity for every fault of the spec");
  addPipelineArgs(sub, cli.get(), "output folder for cells.csv, results.json and recovery.lcrec");
  sub->callback([cli, exit_code] { *exit_code = runTyped(*cli, runRecover); });
}

void addQueryCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<QueryArgs>();
  auto* sub = app.add_subcommand(
      "query",
      "Print the stored recovery motion from a configuration under a fault, or the "
      "cell's status (JSON)");
  sub->add_option("outdir", args->out_dir, "Output folder of lcrun recover (or the .lcrec file)")
      ->required();
  sub->add_option("--at", args->at, "Configuration A,B,... in degrees, one per task joint")
      ->required();
  sub->add_option("--t", args->t,
                  "Time in [0, T] (a time-extended run's file only): the space-time cell holding "
                  "(--at, --t)");
  sub->add_option("--fault", args->fault,
                  "Fault name, e.g. 'frozen(2)'; without it, the cell's status: its verdict, "
                  "L_w and the worst fault");
  sub->add_flag("--pretty", args->pretty, "Indented JSON (default: one line)");
  sub->add_option("--spec", args->spec, "Check that the file was written for this spec");
  sub->add_option("--set", args->sets, "With --spec: parameter override name=value");
  addRobotRootOption(sub, &args->robot_root);
  sub->add_option("--trajectory", args->trajectory,
                  "Also write the recovery motion as a timed joint trajectory to FILE: JSON "
                  "shaped like a ROS JointTrajectory, or CSV when FILE ends in .csv "
                  "(docs/trajectories.md)");
  sub->add_option("--max-speed", args->max_speed,
                  "With --trajectory: the joint speed bound in deg per second (default: the "
                  "run's, else 45)")
      ->check(positiveNumberValidator(1e6, "a joint speed in deg per second", "DEG_PER_S"));
  sub->add_option("--trajectory-rate", args->rate,
                  "With --trajectory: samples per second (default: the run's, else 10)")
      ->check(positiveNumberValidator(1000, "a sample rate in Hz", "HZ"));
  sub->callback([args, exit_code] { *exit_code = runQuery(*args); });
}

void addReportCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ReportArgs>();
  auto* sub = app.add_subcommand(
      "report", "Write report.html, the run's interactive page, for a finished run's folder");
  sub->add_option("outdir", args->out_dir, "Output folder of lcrun run")->required();
  sub->add_option("--spec", args->spec,
                  "The run's spec (default: the path results.json names, with the run's --set "
                  "values): compiled for the robot's kinematics");
  sub->add_option("--set", args->sets, "With --spec: parameter override name=value");
  addRobotRootOption(sub, &args->robot_root);
  sub->add_option("--output", args->output, "Write the page here (default: OUTDIR/report.html)");
  sub->callback([args, exit_code] { *exit_code = runReport(*args); });
}

/// `lcrun chek x.lc`: a first word that is no file but is close to a command name is a typo of
/// the command, not a spec for `lcrun run`. kExitUsageError after saying so, else kExitOk.
int refuseMistypedCommand(const CLI::App& app, const std::string& word) {
  std::error_code ec;
  if (std::filesystem::exists(word, ec)) return kExitOk;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  const std::string near = lang::closestName(word, names);
  if (near.empty()) return kExitOk;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  printError("unknown command '" + word + "'; did you mean '" + near + "'? (commands: " + list +
             "; `lcrun help` describes them)");
  return kExitUsageError;
}

}  // namespace

int runCommandLine(int argc, char** argv) {
  // A broken invariant (LC_CHECK) ends lcrun as an unexpected exception does: exit 3.
  setCheckFailureHandler([] {
    removeTemporaries();
    std::_Exit(kExitInternal);
  });
  CLI::App app{
      "lcrun: interpreter for least-constraint (LC) task specs "
      "(Ralph & Pai, Computing Fault Tolerant Motions for a Robot Manipulator)",
      "lcrun"};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", "lcrun " + lcrunVersion());
  app.footer(std::string("\n`lcrun SPEC [options]` is short for `lcrun run SPEC [options]`.\n") +
             kExitStatusHelp);
  int exit_code = kExitOk;
  addRunCommand(app, &exit_code);
  addCheckCommand(app, &exit_code);
  addEvalCommand(app, &exit_code);
  addDecomposeCommand(app, &exit_code);
  addRecoverCommand(app, &exit_code);
  addQueryCommand(app, &exit_code);
  addReportCommand(app, &exit_code);

  // `lcrun SPEC ...` means `lcrun run SPEC ...`.
  std::vector<std::string> args(argv + 1, argv + argc);
  // (CLI11 2.1 has no get_subcommand_no_throw: look the name up with check_name.)
  const auto is_command = [&](const std::string& name) {
    return !app.get_subcommands([&](const CLI::App* s) { return s->check_name(name); }).empty();
  };
  // `--t=` with nothing after it: CLI11 would report the option missing (or another one).
  for (const std::string& a : args) {
    if (a.size() > 3 && a.rfind("--", 0) == 0 && a.find('=') == a.size() - 1) {
      const std::string name = a.substr(0, a.size() - 1);
      printError(name + " is empty: give it a value (" + name + "=VALUE or " + name + " VALUE)");
      return kExitUsageError;
    }
  }
  if (!args.empty() && args[0] == "help") {
    if (args.size() > 1 && is_command(args[1])) {
      std::cout << app.get_subcommand(args[1])->help();
    } else {
      std::cout << app.help();
    }
    return kExitOk;
  }
  if (!args.empty() && !args[0].empty() && args[0][0] != '-' && !is_command(args[0])) {
    if (const int rc = refuseMistypedCommand(app, args[0]); rc != kExitOk) return rc;
    args.insert(args.begin(), "run");
  }
  std::reverse(args.begin(), args.end());  // CLI11 takes the reversed vector form
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsageError;
  } catch (const std::bad_alloc&) {
    removeTemporaries();
    printError("out of memory");
    return kExitSpecError;
  } catch (const std::exception& e) {
    removeTemporaries();
    printError(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
  return exit_code;
}

}  // namespace lc::cli
