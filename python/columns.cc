#include "python/columns.h"

namespace lc::python {

ColumnKind columnKind(const std::string& name) {
  if (name == "status" || name == "worst_fault" || name == "deciding_literal") {
    return ColumnKind::kText;
  }
  if (name == "violates" || name == "in_cell") return ColumnKind::kBool;
  if (name == "id" || name == "step" || name == "cell" || name == "k" || name == "endpoint_cell" ||
      name == "endpoint_hops" || name == "endpoint_k") {
    return ColumnKind::kInt;
  }
  if (name.size() > 1 && name[0] == 'x' &&
      name.find_first_not_of("0123456789", 1) == std::string::npos) {
    return ColumnKind::kInt;  // x1, x2, ...: lattice indices
  }
  return ColumnKind::kFloat;
}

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

py::object csvToNumpy(const std::string& text, const std::string& source) {
  const std::size_t end = text.find('\n');
  ColumnTable table(std::string_view(text).substr(0, end), source);
  if (end != std::string::npos) table.addRows(std::string_view(text).substr(end + 1));
  return table.toNumpy();
}

}  // namespace lc::python
