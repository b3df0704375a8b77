#pragma once
// `lcrun --set NAME=VALUE`: parsing the text of one override. VALUE is a literal of the
// language: a number with an optional unit (`14`, `-2.5e3`, `30deg`, `0.5rad`), a vector
// `[1, 2, 3]` or a matrix `[[1, 0], [0, 1]]`. The override's text is held in its own SourceFile
// (path "--set") so its errors render like any other located diagnostic.

#include <string>
#include <vector>

#include "lang/ast.h"
#include "lang/diagnostics.h"
#include "lang/value.h"

namespace lc::lang {

struct ParsedOverride {
  std::string name;
  SourceRange name_range;
  SourceRange value_range;
  Value::Kind kind = Value::Kind::kScalar;
  uint32_t rows = 1, cols = 1;  ///< as in Value
  std::vector<double> numbers;  ///< as written (30deg -> 30), row-major
  std::vector<Unit> units;      ///< one per number
};

/// Parses file.text() as NAME=VALUE. False (with located errors in diags) if malformed.
bool parseOverride(const SourceFile& file, DiagnosticEngine& diags, ParsedOverride* out);

}  // namespace lc::lang
