#pragma once
// A param defined as an extremum over the joint limits, `param d = max_over_q(e)` (or
// min_over_q, docs/semantics.md 8), as the front end asks for it and the runtime answers it: the
// front end compiles e to a tape and never solves (lang/compiler.h), runtime/optim/extremum.h
// answers (runtime::solveExtremum). One request shape and one answer shape on both sides.

#include <string>
#include <vector>

#include "ir/tape.h"

namespace lc::runtime {

struct ExtremumRequest {
  std::string param;
  bool maximise = true;
  Tape tape;                   ///< one output, e; variables: the task joints (radians)
  std::vector<double> lo, hi;  ///< the box: the task joints' limits (radians)
  std::string where;           ///< "file:line:col" of the call
  std::string text;            ///< "max_over_q(norm(position(q) - goal))"
};

struct ExtremumAnswer {
  bool ok = false;
  std::string error;       ///< !ok: why no value could be given (shown at the call)
  double value = 0;        ///< the extremum found, attained at `at` (radians for angles)
  std::vector<double> at;  ///< the point (radians), one per task joint
  /// Sound bound: for a maximum the true maximum is <= bound, for a minimum >= bound (+-inf
  /// where the interval evaluation could not bound it, e.g. after a domain error).
  double bound = 0;
  bool certified = false;  ///< |bound - value| within the solver's tolerance
};

}  // namespace lc::runtime
