// The Python module `lcrun` (docs/python.md): compile a spec, evaluate it, run the whole
// pipeline in-process, read a finished run's folder. Every number comes from the program's own
// code (src/): the compile (compile_spec.h), eval (spec_eval.h), the stages (pipeline.h
// computeStages), the cells and path rows exactly as the CSV writers format them (cells_csv.h,
// paths_report.h, report_time.h) read back into numpy columns, and the query answers
// (query_answer.h). So a Run holds the numbers `lcrun` writes for the same spec, for any
// thread count. Errors raise lcrun.Error with the located message the program prints.
//
// This file is the binding table; the pieces: convert.* (values both ways), columns.* (CSV rows
// to numpy), spec_api.* (compile, eval), run_api.* (run, load, cells, paths, query).

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "lang/diagnostics.h"
#include "python/convert.h"
#include "python/run_api.h"
#include "python/spec_api.h"

namespace py = pybind11;
using namespace pybind11::literals;

PYBIND11_MODULE(lcrun, m) {
  using lc::python::Run;
  using lc::python::Spec;
  m.doc() =
      "lcrun: least-constraint task specs (Ralph & Pai): compile, evaluate, run the "
      "decomposition, recovery and paths in-process, read a finished run (docs/python.md)";
  py::register_exception<lc::python::Error>(m, "Error");

  py::class_<Spec>(m, "Spec", "A compiled spec (lcrun.compile)")
      .def("eval", &lc::python::evalPy, "q_deg"_a, "t"_a = py::none(),
           "The spec's values at one configuration (degrees, one per task joint) and, for a "
           "time-extended spec, a time t (default 0), as `lcrun eval` prints them: q_deg, t, "
           "position (mm), util, phi, in_limits, in_fct, grad_util (per degree), literals")
      .def_property_readonly("name", [](const Spec& s) { return s.spec().name; })
      .def_property_readonly("path", [](const Spec& s) { return s.path; })
      .def_property_readonly(
          "sets", [](const Spec& s) { return s.sets; },
          "the --set texts this spec was compiled with")
      .def_property_readonly(
          "joints", [](const Spec& s) { return lc::python::jointNames(s.spec()); },
          "task joint names")
      .def_property_readonly("faults",
                             [](const Spec& s) { return lc::python::faultNames(s.spec()); })
      .def_property_readonly(
          "n_d",
          [](const Spec& s) -> py::object {
            const lc::runtime::GridSpec& g = s.spec().grid;
            return g.byJoint() ? py::cast(g.n_d_joints) : py::cast(g.n_d);
          },
          "cells per 360 deg: a number, or a list (one per task joint) for grid { n_d = [..] }")
      .def_property_readonly("time_extended", [](const Spec& s) { return s.spec().time.extended; })
      .def_property_readonly(
          "warnings",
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
      .def_property_readonly(
          "ft_path", [](const Run& r) { return lc::python::pathPy(r, false); },
          "numpy record array: the rows of ft_path.csv (None: no path block)")
      .def_property_readonly(
          "ji_path", [](const Run& r) { return lc::python::pathPy(r, true); },
          "numpy record array: the rows of ji_path.csv (no rows without "
          "`baseline joint_interpolated`; None: no path block)")
      .def_property_readonly(
          "results", [](const Run& r) { return lc::python::toPython(r.results); },
          "results.json as a dict (process facts under 'run')")
      .def_property_readonly("warnings", [](const Run& r) { return r.warnings; })
      .def_property_readonly(
          "spec",
          [](const Run& r) -> py::object { return r.spec ? py::cast(*r.spec) : py::none(); })
      .def_property_readonly("folder",
                             [](const Run& r) -> py::object {
                               if (r.folder.empty()) return py::none();
                               return py::str(r.folder);
                             })
      .def_property_readonly("time_extended", [](const Run& r) { return r.time_extended; })
      .def("query", &lc::python::queryPy, "q_deg"_a, py::kw_only(), "fault"_a, "t"_a = py::none(),
           "The stored recovery motion from q_deg (degrees) under a fault, as `lcrun query` "
           "prints it; t: the time, for a time-extended run only")
      .def("__repr__", [](const Run& r) {
        const std::string name = r.results.contains("spec") && r.results["spec"].is_object() &&
                                         r.results["spec"].contains("name")
                                     ? r.results["spec"]["name"].dump()
                                     : "?";
        return "<lcrun.Run " + name +
               (r.folder.empty() ? " (in-process)" : " from '" + r.folder + "'") + ">";
      });

  m.def("compile", &lc::python::compileSpecPy, "path"_a, py::kw_only(), "set"_a = py::none(),
        "robot_root"_a = py::none(),
        "Compiles a .lc spec, with param overrides set={'n_d': 10} (as lcrun --set n_d=10) and "
        "robot_root='DIR' confining the robot file (as lcrun --robot-root DIR); raises "
        "lcrun.Error with the located diagnostics");
  m.def("run", &lc::python::runPy, "spec"_a, py::kw_only(), "threads"_a = 0, "time_limit"_a = 0.0,
        "max_memory"_a = "",
        "Runs decompose, recovery and paths in-process (the GIL released; Ctrl-C stops it) and "
        "returns a Run; writes no files. Same numbers as `lcrun run` for any thread count");
  m.def("load", &lc::python::loadPy, "folder"_a,
        "Reads a finished run from its output folder (results.json, recovery.lcrec; cells.csv "
        "and the path CSVs when there)");
}
