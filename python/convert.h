#pragma once
// Between Python and the program's values: the module's exception, JSON to Python objects, and
// Python values (numbers, strings, lists, numpy arrays) to the spec's --set texts.

#include <pybind11/pybind11.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace lc::python {

namespace py = pybind11;

/// Raised to Python as lcrun.Error (a subclass of Exception) with the program's message.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A JSON value as the Python value json.loads would give (objects keep their key order).
template <typename Json>
py::object toPython(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.template get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.template get<uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.template get<std::string>());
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
    case nlohmann::json::value_t::discarded:
      return py::none();
  }
  return py::none();
}

/// One set={...} value as --set text: str as written ("30deg"), int/float in Python's
/// shortest round-trip form, lists (and tuples) as the language's [a, b] (nested: a matrix).
std::string setValueText(const std::string& name, const py::handle& v);

}  // namespace lc::python
