#include "python/run_api.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>

#include "python/columns.h"
#include "python/convert.h"
#include "src/cli/decompose_options.h"
#include "src/io/output_folder.h"
#include "src/pipeline/results.h"
#include "src/pipeline/terminal.h"
#include "src/report/cells_csv.h"
#include "src/report/paths_report.h"
#include "src/report/query_answer.h"
#include "src/report/report_time.h"

namespace lc::python {

/// Waits for the computation on another thread with the GIL released, checking Python's
/// signals every 100 ms: Ctrl-C sets `cancel` (the stages stop soon, the run's own stop path)
/// and raises KeyboardInterrupt once the computation has returned.
runtime::StageResult computeReleasingGil(const cli::PipelineArgs& args, cli::PipelineRun* run,
                                         std::atomic<bool>* cancel) {
  std::string crash;
  auto task = std::async(std::launch::async, [&]() -> runtime::StageResult {
    try {
      return cli::computeStages(args, run);
    } catch (const std::exception& e) {
      crash = e.what();
      return {runtime::StageStatus::kError, "internal error: " + crash};
    }
  });
  bool interrupted = false;
  for (;;) {
    std::future_status st;
    {
      py::gil_scoped_release release;
      st = task.wait_for(std::chrono::milliseconds(100));
    }
    if (st == std::future_status::ready) break;
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      cancel->store(true);
    }
  }
  runtime::StageResult r = task.get();
  if (interrupted) throw py::error_already_set();
  return r;
}

Run runPy(const Spec& s, int threads, double time_limit, const std::string& max_memory) {
  if (threads < 0) throw py::value_error("run: threads must be >= 0 (0 = all cores)");
  if (!std::isfinite(time_limit) || time_limit < 0) {
    throw py::value_error("run: time_limit must be a finite number of seconds >= 0 (0 = no limit)");
  }
  auto run = std::make_shared<cli::PipelineRun>();
  run->last = cli::Stage::kPaths;
  run->compiled = s.compiled;
  cli::PipelineArgs args;
  args.spec = s.path;
  args.sets = s.sets;
  args.robot_root = s.robot_root;
  args.threads = threads;
  args.quiet = true;
  cli::DecomposeCliOptions decomp;
  decomp.max_memory = max_memory;
  std::string error;
  if (!cli::decomposeRequest(decomp, &args.decomp, &error)) throw Error(error);
  run->options = cli::decomposeOptions(s.spec(), args.decomp);
  run->options.keep_deciding = !s.spec().time.extended;  // r.cells has cells.csv's columns
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  run->control.threads = threads > 0 ? threads : cli::hardwareThreads();
  run->control.cancel = cancel.get();
  cli::applyTimeLimit(&run->control, time_limit);
  const runtime::StageResult r = computeReleasingGil(args, run.get(), cancel.get());
  run->control.cancel = nullptr;  // the flag dies with this call
  if (!r.ok()) throw Error(r.message);
  Run out;
  out.run = run;
  out.spec = s;
  out.time_extended = s.spec().time.extended;
  out.warnings = run->warnings;
  const runtime::CompiledSpec& spec = s.spec();
  uint64_t store_bytes = 0;
  if (out.time_extended) {
    store_bytes = runtime::timeRecoveryStoreBytes(spec, run->time.table);
  } else {
    store_bytes = runtime::recoveryStoreBytes(spec, run->table.lattice, run->recovery);
  }
  out.results = cli::buildResults(*run, store_bytes);
  return out;
}

py::object cellsPy(Run& r) {
  if (r.cells_cache) return r.cells_cache;
  if (r.run) {
    const cli::PipelineRun& run = *r.run;
    const runtime::CompiledSpec& spec = run.spec();
    std::unique_ptr<ColumnTable> table;
    {
      py::gil_scoped_release release;
      std::string line;
      if (r.time_extended) {
        const cli::TimeRun& t = run.time;
        std::vector<int32_t> x(static_cast<std::size_t>(t.table.lattice.dims()));
        table = std::make_unique<ColumnTable>(cli::timeCellsCsvHeader(spec, t), "cells");
        for (runtime::StId c = 0; c < t.table.size(); ++c) {
          line.clear();
          cli::appendTimeCellsCsvRow(c, spec, t, &x, &line);
          table->addRow(line);
        }
      } else {
        std::vector<int32_t> x(static_cast<std::size_t>(run.table.lattice.dims()));
        table = std::make_unique<ColumnTable>(cli::cellsCsvHeader(spec, run.table, &run.recovery),
                                              "cells");
        for (uint64_t c = 0; c < run.table.status.size(); ++c) {
          line.clear();
          cli::appendCellsCsvRow(static_cast<runtime::CellId>(c), spec, run.table, &run.recovery,
                                 &x, &line);
          table->addRow(line);
        }
      }
    }
    r.cells_cache = table->toNumpy();
    return r.cells_cache;
  }
  const std::string path = (std::filesystem::path(r.folder) / "cells.csv").string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw Error("'" + r.folder +
                "' has no cells.csv: `lcrun run` writes it with --export-cells "
                "(or output { export_cells = true } in the spec); decompose and recover always do");
  }
  std::string text, error;
  if (!cli::readRegularFile(path, UINT64_MAX, &text, &error)) throw Error(error);
  r.cells_cache = csvToNumpy(text, "'" + path + "'");
  return r.cells_cache;
}

py::object pathPy(const Run& r, bool ji) {
  const char* file = ji ? "ji_path.csv" : "ft_path.csv";
  if (r.run) {
    const runtime::CompiledSpec& spec = r.run->spec();
    if (spec.paths.empty()) return py::none();
    return csvToNumpy(r.time_extended ? cli::timePathCsv(spec, r.run->time, ji)
                                      : cli::pathCsv(spec, ji ? r.run->paths.ji : r.run->paths.ft),
                      file);
  }
  const std::string path = (std::filesystem::path(r.folder) / file).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return py::none();
  std::string text, error;
  if (!cli::readRegularFile(path, 1u << 30, &text, &error)) throw Error(error);
  return csvToNumpy(text, "'" + path + "'");
}

/// The stored recovery motions of an in-process run: the bytes lcrun writes to recovery.lcrec,
/// decoded as `lcrun query` reads them (built on the first query).
void ensureStore(Run& r) {
  if (r.store || r.time_store || !r.run) return;
  const cli::PipelineRun& run = *r.run;
  py::gil_scoped_release release;
  if (r.time_extended) {
    auto store = std::make_shared<runtime::TimeRecoveryStore>();
    const std::string bytes =
        runtime::encodeTimeRecoveryStore(run.spec(), run.time.table, run.time.rec);
    if (const runtime::StageResult d =
            runtime::decodeTimeRecoveryStore(bytes, "the run", store.get());
        !d.ok()) {
      throw Error(d.message);
    }
    r.time_store = store;
  } else {
    auto store = std::make_shared<runtime::RecoveryStore>();
    const std::string bytes =
        runtime::encodeRecoveryStore(run.spec(), run.table.lattice, run.recovery);
    if (const runtime::StageResult d = runtime::decodeRecoveryStore(bytes, "the run", store.get());
        !d.ok()) {
      throw Error(d.message);
    }
    r.store = store;
  }
}

py::object queryPy(Run& r, const std::vector<double>& q_deg, const std::string& fault,
                   const std::optional<double>& t) {
  ensureStore(r);
  if (r.time_extended != t.has_value()) {
    throw Error(r.time_extended
                    ? "query: this run is time-extended: give the time, query(q_deg, fault=..., "
                      "t=T) with T in [0, horizon]"
                    : "query: t: this run is time-free (its recovery motions hold at every time)");
  }
  const runtime::Lattice& lattice = r.time_extended ? r.time_store->lattice : r.store->lattice;
  if (static_cast<int>(q_deg.size()) != lattice.dims()) {
    const std::size_t n = q_deg.size();
    throw Error("query: q_deg gives " + std::to_string(n) + (n == 1 ? " value" : " values") +
                "; the run has " + std::to_string(lattice.dims()) +
                " task joints (one angle per joint, in degrees)");
  }
  if (t && !(*t >= 0))
    throw Error("query: t = " + std::to_string(*t) +
                " is before the run's start (times are in [0, T])");
  std::vector<std::string> names;
  if (r.time_extended) {
    for (const runtime::TimeStoredRecursion& f : r.time_store->faults) names.push_back(f.name);
  } else {
    for (const runtime::StoredFault& f : r.store->faults) names.push_back(f.name);
  }
  std::string error;
  const int w = cli::findStoredFault(names, fault, &error);
  if (w < 0) throw Error(error);
  const runtime::CellId cell = cli::cellAtDeg(lattice, q_deg, &error);
  if (cell == runtime::kNoCell) throw Error(error);
  nlohmann::json answer;
  if (r.time_extended) {
    if (!cli::timeQueryAnswer(*r.time_store, w, cell, *t,
                              "t = " + py::repr(py::float_(*t)).cast<std::string>(), q_deg, &answer,
                              &error)) {
      throw Error(error);
    }
  } else {
    runtime::StoredPath p;
    if (!cli::timeFreeQueryAnswer(*r.store, w, cell, q_deg, &answer, &p, &error))
      throw Error(error);
  }
  return toPython(answer);
}

Run loadPy(const std::string& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw Error("load: '" + folder + "' is not a folder (give the output folder of an lcrun run)");
  }
  Run r;
  r.folder = folder;
  const std::string results = (std::filesystem::path(folder) / "results.json").string();
  const std::string store = (std::filesystem::path(folder) / "recovery.lcrec").string();
  std::string text, error;
  if (!cli::readRegularFile(results, 1u << 30, &text, &error)) throw Error("load: " + error);
  r.results = nlohmann::json::parse(text, nullptr, false);
  if (!r.results.is_object()) throw Error("load: '" + results + "' is not a JSON object");
  r.time_extended = r.results.contains("time");
  {
    py::gil_scoped_release release;
    runtime::StageResult s;
    cli::FileDigest digest;
    if (r.time_extended) {
      auto ts = std::make_shared<runtime::TimeRecoveryStore>();
      s = runtime::loadTimeRecoveryStore(store, ts.get());
      digest = {ts->file_bytes, ts->file_fnv1a64};
      r.time_store = ts;
    } else {
      auto st = std::make_shared<runtime::RecoveryStore>();
      s = runtime::loadRecoveryStore(store, st.get());
      digest = {st->file_bytes, st->file_fnv1a64};
      r.store = st;
    }
    if (!s.ok()) throw Error("load: " + s.message);
    // The two files must be one run's (its manifest), never files of two runs (docs/outputs.md).
    if (!cli::checkOutputSet(folder, {"recovery.lcrec", "results.json"},
                             {{"recovery.lcrec", digest}}, &error)) {
      throw Error("load: " + error);
    }
  }
  return r;
}

}  // namespace lc::python
