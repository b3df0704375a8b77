#include "lang/value.h"

namespace lc::lang {

const char* dimPhrase(Dim d) {
  switch (d) {
    case Dim::kFree:
      return "a number";
    case Dim::kScalar:
      return "a plain number";
    case Dim::kAngle:
      return "an angle";
    case Dim::kLength:
      return "a length";
  }
  return "a number";
}

std::string Value::shapePhrase() const {
  switch (kind) {
    case Kind::kError:
      return "an invalid value";
    case Kind::kScalar:
      return "a scalar";
    case Kind::kVector:
      return "a vector of " + std::to_string(rows);
    case Kind::kMatrix:
      return "a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix";
  }
  return "a value";
}

}  // namespace lc::lang
