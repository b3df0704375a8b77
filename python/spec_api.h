#pragma once
// lcrun.compile and lcrun.Spec: a compiled spec, evaluated at one configuration as `lcrun eval`
// prints it.

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lang/compiler.h"

namespace lc::python {

namespace py = pybind11;

/// A compiled spec (lcrun.compile).
struct Spec {
  std::shared_ptr<const lang::CompileResult> compiled;
  std::string path;
  std::vector<std::string> sets;
  std::string robot_root;  ///< robot_root= of compile: the robot path had to resolve inside it
  const runtime::CompiledSpec& spec() const { return compiled->spec; }
};

/// lcrun.compile(path, set={...}): the compile, or lcrun.Error with the located diagnostics.
Spec compileSpecPy(const std::string& path, const std::optional<py::dict>& set,
                   const std::optional<std::string>& robot_root);

/// Spec.eval(q_deg, t): what `lcrun eval` prints, as a dict; q_deg in degrees, finite; t only
/// for a time-extended spec (default 0).
py::object evalPy(const Spec& s, const std::vector<double>& q_deg, std::optional<double> t);

std::vector<std::string> jointNames(const runtime::CompiledSpec& spec);
std::vector<std::string> faultNames(const runtime::CompiledSpec& spec);

}  // namespace lc::python
