#include "python/spec_api.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "python/convert.h"
#include "src/pipeline/compile_spec.h"
#include "src/report/spec_eval.h"

namespace lc::python {

Spec compileSpecPy(const std::string& path, const std::optional<py::dict>& set,
                   const std::optional<std::string>& robot_root) {
  Spec s;
  s.path = path;
  if (robot_root && robot_root->empty()) {
    throw py::value_error("compile: robot_root must name a folder (None: robot files anywhere)");
  }
  s.robot_root = robot_root.value_or("");
  if (set) {
    for (const auto& [k, v] : *set) {
      const std::string name = py::str(k).cast<std::string>();
      s.sets.push_back(name + "=" + setValueText(name, v));
    }
  }
  lang::CompileResult result;
  {
    py::gil_scoped_release release;
    result = cli::compileSpec(path, s.sets, nullptr, 0, s.robot_root);
  }
  if (!result.ok()) {
    std::string text = lang::renderAll(result.diags, false);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    throw Error(text);
  }
  s.compiled = std::make_shared<const lang::CompileResult>(std::move(result));
  return s;
}

py::object evalPy(const Spec& s, const std::vector<double>& q_deg, std::optional<double> t) {
  for (std::size_t i = 0; i < q_deg.size(); ++i) {
    if (!std::isfinite(q_deg[i])) {
      throw Error("eval: q_deg[" + std::to_string(i) +
                  "] = " + py::repr(py::float_(q_deg[i])).cast<std::string>() +
                  " is not a finite number (one angle per task joint, in degrees)");
    }
  }
  if (const std::string e = cli::jointCountError(s.spec(), q_deg.size()); !e.empty()) {
    throw Error("eval: q_deg gives " + e);
  }
  if (t && !std::isfinite(*t)) {
    throw Error("eval: t = " + py::repr(py::float_(*t)).cast<std::string>() +
                " is not a finite number (a time in [0, T])");
  }
  if (const std::string e = cli::timeError(s.spec(), t); !e.empty()) throw Error("eval: " + e);
  nlohmann::ordered_json out;
  std::string error;
  if (!cli::evalSpecAt(s.spec(), q_deg, t, &out, &error)) throw Error(error);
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

}  // namespace lc::python
