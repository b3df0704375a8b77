// The Python module `lcrun` (docs/python.md): compile a spec, evaluate it, run the whole
// pipeline in-process, read a finished run's folder. Every number comes from the program's own
// code (src/): the compile (compile_spec.h), eval (spec_eval.h), the stages (pipeline.h
// computeStages), the cells and path rows exactly as the CSV writers format them (cells_csv.h,
// paths_report.h, report_time.h) read back into numpy columns, and the query answers
// (query_answer.h). So a Run holds the numbers `lcrun` writes for the same spec, for any
// thread count. Errors raise lcrun.Error with the located message the program prints.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"
#include "src/report/cells_csv.h"
#include "src/cli/decompose_options.h"
#include "src/pipeline/compile_spec.h"
#include "src/io/output_folder.h"
#include "src/report/paths_report.h"
#include "src/pipeline/pipeline.h"
#include "src/pipeline/results.h"
#include "src/report/query_answer.h"
#include "src/report/report_time.h"
#include "src/report/spec_eval.h"
#include "src/pipeline/terminal.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace lc::python {

/// Raised to Python as lcrun.Error (a subclass of Exception) with the program's message.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---- JSON to Python -------------------------------------------------------------------------

/// A JSON value as the Python value json.loads would give (objects keep their key order).
template <typename Json>
py::object toPython(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.template get<int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.template get<uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string: return py::str(j.template get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const Json& v : j) list.append(toPython(v));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (auto it = j.begin(); it != j.end(); ++it) dict[py::str(it.key())] = toPython(it.value());
      return dict;
    }
    case nlohmann::json::value_t::binary:
    case nlohmann::json::value_t::discarded: return py::none();
  }
  return py::none();
}

// ---- CSV rows to numpy columns --------------------------------------------------------------

/// What a column of the program's CSV files holds, by its name (cells.csv, ft_path.csv,
/// ji_path.csv, and their time-extended forms): counts and ids are integers (-1 where the
/// field is empty), `violates` / `in_cell` booleans, `status` and `worst_fault` text, every
/// other column a float (NaN where the field is empty).
enum class ColumnKind { kInt, kBool, kText, kFloat };

ColumnKind columnKind(const std::string& name) {
  if (name == "status" || name == "worst_fault") return ColumnKind::kText;
  if (name == "violates" || name == "in_cell") return ColumnKind::kBool;
  if (name == "id" || name == "step" || name == "cell" || name == "k" ||
      name == "endpoint_cell" || name == "endpoint_hops" || name == "endpoint_k") {
    return ColumnKind::kInt;
  }
  if (name.size() > 1 && name[0] == 'x' &&
      name.find_first_not_of("0123456789", 1) == std::string::npos) {
    return ColumnKind::kInt;  // x1, x2, ...: lattice indices
  }
  return ColumnKind::kFloat;
}

/// Splits one CSV line (RFC 4180 quoting, as appendCsvField writes it; no '\n' inside).
void splitCsv(std::string_view line, std::vector<std::string>* fields) {
  fields->clear();
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields->push_back(std::move(field));
      field.clear();
    } else if (c != '\r') {
      field.push_back(c);
    }
  }
  fields->push_back(std::move(field));
}

/// The columns of one CSV table, filled row by row without the GIL, turned into a numpy
/// record array (a structured array with attribute access) with it.
class ColumnTable {
 public:
  /// `source` names the table in messages ("'out/x/cells.csv'").
  ColumnTable(std::string_view header, std::string source) : source_(std::move(source)) {
    splitCsv(trimNewline(header), &fields_);
    for (const std::string& n : fields_) columns_.push_back({n, columnKind(n), {}, {}, {}, {}});
  }

  /// Adds one row (a line with or without its '\n'). Throws Error naming the row when it has
  /// the wrong number of fields or a field that is not a number where one is due.
  void addRow(std::string_view line) {
    splitCsv(trimNewline(line), &fields_);
    ++rows_;
    if (fields_.size() != columns_.size()) {
      throw Error(source_ + ": row " + std::to_string(rows_) + " has " +
                  std::to_string(fields_.size()) + " fields, the header " +
                  std::to_string(columns_.size()));
    }
    for (std::size_t i = 0; i < columns_.size(); ++i) add(&columns_[i], fields_[i]);
  }

  /// Adds every row of `text` (a whole file after its header line).
  void addRows(std::string_view text) {
    while (!text.empty()) {
      const std::size_t end = text.find('\n');
      const std::string_view line = text.substr(0, end);
      if (!trimNewline(line).empty()) addRow(line);
      if (end == std::string_view::npos) break;
      text.remove_prefix(end + 1);
    }
  }

  /// The table as numpy.recarray, one field per column in the file's order.
  py::object toNumpy() const {
    py::module_ np = py::module_::import("numpy");
    py::list arrays, names;
    for (const Column& c : columns_) {
      names.append(c.name);
      switch (c.kind) {
        case ColumnKind::kInt: arrays.append(py::array_t<int64_t>(c.ints.size(), c.ints.data())); break;
        case ColumnKind::kFloat:
          arrays.append(py::array_t<double>(c.floats.size(), c.floats.data()));
          break;
        case ColumnKind::kBool:
          arrays.append(py::array_t<uint8_t>(c.ints8.size(), c.ints8.data()).attr("astype")("bool"));
          break;
        case ColumnKind::kText: {
          // Few distinct values (statuses, fault names): one array of them, indexed by code.
          py::list values;
          std::size_t width = 1;
          for (const std::string& v : c.dictionary) {
            values.append(v);
            width = std::max(width, py::len(py::str(v)));
          }
          const std::string dtype = "U" + std::to_string(width);
          py::object table = np.attr("array")(values, "dtype"_a = dtype);
          if (c.dictionary.empty()) table = np.attr("zeros")(1, "dtype"_a = dtype);
          arrays.append(table[py::array_t<int32_t>(c.ints32.size(), c.ints32.data())]);
          break;
        }
      }
    }
    return np.attr("rec").attr("fromarrays")(arrays, "names"_a = names);
  }

 private:
  struct Column {
    std::string name;
    ColumnKind kind;
    std::vector<int64_t> ints;
    std::vector<double> floats;
    std::vector<uint8_t> ints8;
    std::vector<int32_t> ints32;  ///< text: codes into dictionary
    std::vector<std::string> dictionary = {};
  };

  static std::string_view trimNewline(std::string_view s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
    return s;
  }

  void bad(const Column& c, const std::string& field) const {
    throw Error(source_ + ": row " + std::to_string(rows_) + ", column '" + c.name + "': '" +
                field + "' is not " + (c.kind == ColumnKind::kBool ? "true or false" : "a number"));
  }

  void add(Column* c, const std::string& field) {
    const char* b = field.data();
    const char* e = b + field.size();
    switch (c->kind) {
      case ColumnKind::kInt: {
        int64_t v = -1;
        if (!field.empty()) {
          const auto r = std::from_chars(b, e, v);
          if (r.ec != std::errc() || r.ptr != e) bad(*c, field);
        }
        c->ints.push_back(v);
        return;
      }
      case ColumnKind::kFloat: {
        double v = std::nan("");
        if (!field.empty()) {
          const auto r = std::from_chars(b, e, v);
          if (r.ec != std::errc() || r.ptr != e) {
            // from_chars refuses "inf"/"-inf" spelled as to_chars writes them: accept those.
            if (field == "inf") v = INFINITY;
            else if (field == "-inf") v = -INFINITY;
            else bad(*c, field);
          }
        }
        c->floats.push_back(v);
        return;
      }
      case ColumnKind::kBool:
        if (field != "true" && field != "false") bad(*c, field);
        c->ints8.push_back(field == "true" ? 1 : 0);
        return;
      case ColumnKind::kText: {
        std::size_t code = 0;
        while (code < c->dictionary.size() && c->dictionary[code] != field) ++code;
        if (code == c->dictionary.size()) c->dictionary.push_back(field);
        c->ints32.push_back(static_cast<int32_t>(code));
        return;
      }
    }
  }

  std::string source_;
  std::vector<Column> columns_;
  std::vector<std::string> fields_;
  uint64_t rows_ = 0;
};

/// A whole CSV text (the path files) as a record array.
py::object csvToNumpy(const std::string& text, const std::string& source) {
  const std::size_t end = text.find('\n');
  ColumnTable table(std::string_view(text).substr(0, end), source);
  if (end != std::string::npos) table.addRows(std::string_view(text).substr(end + 1));
  return table.toNumpy();
}

// ---- Spec -----------------------------------------------------------------------------------

/// A compiled spec (lcrun.compile).
struct Spec {
  std::shared_ptr<const lang::CompileResult> compiled;
  std::string path;
  std::vector<std::string> sets;
  const runtime::CompiledSpec& spec() const { return compiled->spec; }
};

/// One set={...} value as --set text: str as written ("30deg"), int/float in Python's
/// shortest round-trip form, lists (and tuples) as the language's [a, b] (nested: a matrix).
std::string setValueText(const std::string& name, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) {
    throw py::type_error("set: '" + name + "' is a bool; give a number, a list or a string");
  }
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    return py::repr(v).cast<std::string>();
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    bool first = true;
    for (const py::handle item : v) {
      out += (first ? "" : ", ") + setValueText(name, item);
      first = false;
    }
    return out + "]";
  }
  // numpy scalars and other numbers: their float value.
  if (py::hasattr(v, "__float__")) {
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  }
  throw py::type_error("set: '" + name + "' has a " +
                       py::str(v.get_type().attr("__name__")).cast<std::string>() +
                       " value; give a number, a list or a string");
}

Spec compileSpecPy(const std::string& path, const std::optional<py::dict>& set) {
  Spec s;
  s.path = path;
  if (set) {
    for (const auto& [k, v] : *set) {
      const std::string name = py::str(k).cast<std::string>();
      s.sets.push_back(name + "=" + setValueText(name, v));
    }
  }
  lang::CompileResult result;
  {
    py::gil_scoped_release release;
    result = cli::compileSpec(path, s.sets);
  }
  if (!result.ok()) {
    std::string text = lang::renderAll(result.diags, false);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    throw Error(text);
  }
  s.compiled = std::make_shared<const lang::CompileResult>(std::move(result));
  return s;
}

py::object evalPy(const Spec& s, const std::vector<double>& q_deg) {
  if (const std::string e = cli::jointCountError(s.spec(), q_deg.size()); !e.empty()) {
    throw Error("eval: q_deg gives " + e);
  }
  nlohmann::ordered_json out;
  std::string error;
  if (!cli::evalSpecAt(s.spec(), q_deg, &out, &error)) throw Error(error);
  return toPython(out);
}

std::vector<std::string> jointNames(const runtime::CompiledSpec& spec) {
  std::vector<std::string> names;
  for (const runtime::JointSpec& j : spec.joints) names.push_back(j.name);
  return names;
}

std::vector<std::string> faultNames(const runtime::CompiledSpec& spec) {
  std::vector<std::string> names;
  for (const runtime::FaultSpec& f : spec.faults) names.push_back(f.name);
  return names;
}

// ---- Run ------------------------------------------------------------------------------------

/// A run: computed in-process (lcrun.run) or read from its output folder (lcrun.load).
struct Run {
  std::shared_ptr<cli::PipelineRun> run;  ///< in-process; null when loaded
  std::optional<Spec> spec;               ///< in-process
  std::string folder;                     ///< loaded: the output folder
  bool time_extended = false;
  nlohmann::json results;                 ///< results.json (built, or read)
  std::vector<std::string> warnings;
  // The stored recovery motions the queries read (built from the run, or the folder's file).
  std::shared_ptr<runtime::RecoveryStore> store;
  std::shared_ptr<runtime::TimeRecoveryStore> time_store;
  py::object cells_cache;
};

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
  auto run = std::make_shared<cli::PipelineRun>();
  run->last = cli::Stage::kPaths;
  run->compiled = s.compiled;
  cli::PipelineArgs args;
  args.spec = s.path;
  args.sets = s.sets;
  args.threads = threads;
  args.quiet = true;
  cli::DecomposeCliOptions decomp;
  decomp.max_memory = max_memory;
  std::string error;
  if (!cli::decomposeRequest(decomp, &args.decomp, &error)) throw Error(error);
  run->options = cli::decomposeOptions(s.spec(), args.decomp);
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

/// Run.cells: one row per cell, the columns of cells.csv (docs/outputs.md).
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
        table = std::make_unique<ColumnTable>(
            cli::cellsCsvHeader(spec, run.table, &run.recovery), "cells");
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
    throw Error("'" + r.folder + "' has no cells.csv: `lcrun run` writes it with --export-cells "
                "(or output { export_cells = true } in the spec); decompose and recover always do");
  }
  std::string text, error;
  if (!cli::readRegularFile(path, UINT64_MAX, &text, &error)) throw Error(error);
  r.cells_cache = csvToNumpy(text, "'" + path + "'");
  return r.cells_cache;
}

/// Run.ft_path / Run.ji_path: the rows of ft_path.csv / ji_path.csv (no rows when there is no
/// such path: results.json "paths" says why); None when the spec has no path block.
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
    if (const runtime::StageResult d = runtime::decodeTimeRecoveryStore(bytes, "the run", store.get());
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
  if (t && !(*t >= 0)) throw Error("query: t = " + std::to_string(*t) + " is before the run's start (times are in [0, T])");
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
                              "t = " + py::repr(py::float_(*t)).cast<std::string>(), q_deg,
                              &answer, &error)) {
      throw Error(error);
    }
  } else {
    runtime::StoredPath p;
    if (!cli::timeFreeQueryAnswer(*r.store, w, cell, q_deg, &answer, &p, &error)) throw Error(error);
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

PYBIND11_MODULE(lcrun, m) {
  using lc::python::Run;
  using lc::python::Spec;
  m.doc() = "lcrun: least-constraint task specs (Ralph & Pai): compile, evaluate, run the "
            "decomposition, recovery and paths in-process, read a finished run (docs/python.md)";
  py::register_exception<lc::python::Error>(m, "Error");

  py::class_<Spec>(m, "Spec", "A compiled spec (lcrun.compile)")
      .def("eval", &lc::python::evalPy, "q_deg"_a,
           "The spec's values at one configuration (degrees, one per task joint), as `lcrun "
           "eval` prints them: q_deg, position (mm), util, phi, in_limits, in_fct, grad_util "
           "(per degree), literals")
      .def_property_readonly("name", [](const Spec& s) { return s.spec().name; })
      .def_property_readonly("path", [](const Spec& s) { return s.path; })
      .def_property_readonly("sets", [](const Spec& s) { return s.sets; },
                             "the --set texts this spec was compiled with")
      .def_property_readonly("joints", [](const Spec& s) { return lc::python::jointNames(s.spec()); },
                             "task joint names")
      .def_property_readonly("faults", [](const Spec& s) { return lc::python::faultNames(s.spec()); })
      .def_property_readonly(
          "n_d",
          [](const Spec& s) -> py::object {
            const lc::runtime::GridSpec& g = s.spec().grid;
            return g.byJoint() ? py::cast(g.n_d_joints) : py::cast(g.n_d);
          },
          "cells per 360 deg: a number, or a list (one per task joint) for grid { n_d = [..] }")
      .def_property_readonly("time_extended", [](const Spec& s) { return s.spec().time.extended; })
      .def_property_readonly("warnings",
                             [](const Spec& s) {
                               std::string t = lc::lang::renderAll(s.compiled->diags, false);
                               while (!t.empty() && t.back() == '\n') t.pop_back();
                               return t;
                             },
                             "the compile's warnings, rendered as lcrun prints them")
      .def("__repr__", [](const Spec& s) {
        return "<lcrun.Spec '" + s.spec().name + "' from '" + s.path + "', " +
               std::to_string(s.spec().joints.size()) + " task joints, " +
               std::to_string(s.spec().faults.size()) + " faults>";
      });

  py::class_<Run>(m, "Run", "A finished run: lcrun.run (in-process) or lcrun.load (a folder)")
      .def_property_readonly("cells", &lc::python::cellsPy,
                             "numpy record array, one row per cell: the columns of cells.csv "
                             "(id, x1.., status, util_lo, util_hi, Lw, worst_fault, L_<fault>.., "
                             "L_lo_<fault>..)")
      .def_property_readonly("ft_path", [](const Run& r) { return lc::python::pathPy(r, false); },
                             "numpy record array: the rows of ft_path.csv (None: no path block)")
      .def_property_readonly("ji_path", [](const Run& r) { return lc::python::pathPy(r, true); },
                             "numpy record array: the rows of ji_path.csv (no rows without "
                             "`baseline joint_interpolated`; None: no path block)")
      .def_property_readonly("results",
                             [](const Run& r) { return lc::python::toPython(r.results); },
                             "results.json as a dict (process facts under 'run')")
      .def_property_readonly("warnings", [](const Run& r) { return r.warnings; })
      .def_property_readonly("spec", [](const Run& r) -> py::object {
        return r.spec ? py::cast(*r.spec) : py::none();
      })
      .def_property_readonly("folder", [](const Run& r) -> py::object {
        if (r.folder.empty()) return py::none();
        return py::str(r.folder);
      })
      .def_property_readonly("time_extended", [](const Run& r) { return r.time_extended; })
      .def("query", &lc::python::queryPy, "q_deg"_a, py::kw_only(), "fault"_a,
           "t"_a = py::none(),
           "The stored recovery motion from q_deg (degrees) under a fault, as `lcrun query` "
           "prints it; t: the time, for a time-extended run only")
      .def("__repr__", [](const Run& r) {
        const std::string name = r.results.contains("spec") && r.results["spec"].is_object() &&
                                         r.results["spec"].contains("name")
                                     ? r.results["spec"]["name"].dump()
                                     : "?";
        return "<lcrun.Run " + name + (r.folder.empty() ? " (in-process)" : " from '" + r.folder + "'") + ">";
      });

  m.def("compile", &lc::python::compileSpecPy, "path"_a, py::kw_only(), "set"_a = py::none(),
        "Compiles a .lc spec, with param overrides set={'n_d': 10} (as lcrun --set n_d=10); "
        "raises lcrun.Error with the located diagnostics");
  m.def("run", &lc::python::runPy, "spec"_a, py::kw_only(), "threads"_a = 0,
        "time_limit"_a = 0.0, "max_memory"_a = "",
        "Runs decompose, recovery and paths in-process (the GIL released; Ctrl-C stops it) and "
        "returns a Run; writes no files. Same numbers as `lcrun run` for any thread count");
  m.def("load", &lc::python::loadPy, "folder"_a,
        "Reads a finished run from its output folder (results.json, recovery.lcrec; cells.csv "
        "and the path CSVs when there)");
}
