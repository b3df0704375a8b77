#pragma once
// lcrun.run, lcrun.load and lcrun.Run: the pipeline run in-process (the program's own stages,
// the GIL released) or a finished run read from its folder; its cells and paths as numpy
// record arrays and its stored recovery motions as `lcrun query` answers them.

#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "python/spec_api.h"
#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"
#include "src/pipeline/pipeline.h"

namespace lc::python {

namespace py = pybind11;

/// A run: computed in-process (lcrun.run) or read from its output folder (lcrun.load).
struct Run {
  std::shared_ptr<cli::PipelineRun> run;  ///< in-process; null when loaded
  std::optional<Spec> spec;               ///< in-process
  std::string folder;                     ///< loaded: the output folder
  bool time_extended = false;
  nlohmann::json results;  ///< results.json (built, or read)
  std::vector<std::string> warnings;
  // The stored recovery motions the queries read (built from the run, or the folder's file).
  std::shared_ptr<runtime::RecoveryStore> store;
  std::shared_ptr<runtime::TimeRecoveryStore> time_store;
  py::object cells_cache;
};

/// lcrun.run(spec, threads=, time_limit=, max_memory=): decompose, recovery and paths.
Run runPy(const Spec& s, int threads, double time_limit, const std::string& max_memory);

/// Run.cells: one row per cell, the columns of cells.csv (docs/outputs.md).
py::object cellsPy(Run& r);

/// Run.ft_path / Run.ji_path: the rows of ft_path.csv / ji_path.csv (no rows when there is no
/// such path: results.json "paths" says why); None when the spec has no path block.
py::object pathPy(const Run& r, bool ji);

/// Run.query(q_deg, fault=, t=): the stored recovery motion, as `lcrun query` prints it.
py::object queryPy(Run& r, const std::vector<double>& q_deg, const std::string& fault,
                   const std::optional<double>& t);

/// lcrun.load(folder): a finished run from its output folder.
Run loadPy(const std::string& folder);

}  // namespace lc::python
