#include "python/convert.h"

namespace lc::python {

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
  // numpy arrays (and numpy scalars): their Python values, as lists where they are arrays.
  if (py::hasattr(v, "tolist") && !py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v)) {
    return setValueText(name, v.attr("tolist")());
  }
  // Other numbers: their float value.
  if (py::hasattr(v, "__float__")) {
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  }
  throw py::type_error("set: '" + name + "' has a " +
                       py::str(v.get_type().attr("__name__")).cast<std::string>() +
                       " value; give a number, a list or a string");
}

}  // namespace lc::python
