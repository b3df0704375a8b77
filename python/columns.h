#pragma once
// The program's CSV rows (cells.csv, the path files) read back into numpy record arrays, so a
// Run's numbers are the file's.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "python/convert.h"

namespace lc::python {

namespace py = pybind11;
using namespace pybind11::literals;

/// What a column of the program's CSV files holds, by its name (cells.csv, ft_path.csv,
/// ji_path.csv, and their time-extended forms): counts and ids are integers (-1 where the
/// field is empty), `violates` / `in_cell` booleans, `status` and `worst_fault` text, every
/// other column a float (NaN where the field is empty).
enum class ColumnKind { kInt, kBool, kText, kFloat };

ColumnKind columnKind(const std::string& name);

/// Splits one CSV line (RFC 4180 quoting, as appendCsvField writes it; no '\n' inside).
void splitCsv(std::string_view line, std::vector<std::string>* fields);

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
        case ColumnKind::kInt:
          arrays.append(py::array_t<int64_t>(c.ints.size(), c.ints.data()));
          break;
        case ColumnKind::kFloat:
          arrays.append(py::array_t<double>(c.floats.size(), c.floats.data()));
          break;
        case ColumnKind::kBool:
          arrays.append(
              py::array_t<uint8_t>(c.ints8.size(), c.ints8.data()).attr("astype")("bool"));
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
            if (field == "inf")
              v = INFINITY;
            else if (field == "-inf")
              v = -INFINITY;
            else
              bad(*c, field);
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
py::object csvToNumpy(const std::string& text, const std::string& source);

}  // namespace lc::python
