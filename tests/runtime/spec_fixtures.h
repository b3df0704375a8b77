#pragma once
// Hand-built CompiledSpecs for the containment and decomposition tests (runtime_tests links
// lc_runtime only, so no front end): a planar 2R arm (unit links, standard DH, alpha 0) and
// joint-space formulas whose inside cells can be counted by hand.

#include <cmath>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/units.h"
#include "tests/runtime/tape_builder.h"

namespace lc::runtime::testing {

/// Radians of d degrees, as spec literals are converted (tests/runtime/eval uses it too).
inline double deg(double d) { return radiansMulFirst(d); }

inline JointSpec joint(const char* name, double lo_deg, double hi_deg) {
  JointSpec j;
  j.name = name;
  j.lo = radiansMulFirst(lo_deg);
  j.hi = radiansMulFirst(hi_deg);
  return j;
}

/// Formula helpers: node indices are returned.
inline uint32_t addLiteral(Formula* f, uint32_t output) {
  Formula::Node n;
  n.kind = Formula::Kind::kLiteral;
  n.output = output;
  f->nodes.push_back(n);
  return static_cast<uint32_t>(f->nodes.size() - 1);
}
inline uint32_t addNode(Formula* f, Formula::Kind kind, std::vector<uint32_t> children) {
  Formula::Node n;
  n.kind = kind;
  n.children = std::move(children);
  f->nodes.push_back(n);
  return static_cast<uint32_t>(f->nodes.size() - 1);
}

/// Planar 2R with unit links: p = (cos q1 + cos(q1+q2), sin q1 + sin(q1+q2)), |p| = 2|cos(q2/2)|.
/// Outputs: 0 util = |p| / 2, 1 reach literal r - |p| <= 0, and (with_obstacle) 2 the obstacle
/// literal rho - |p - c| <= 0 for a disc of radius rho at c.
inline CompiledSpec planar2rSpec(double r, bool with_obstacle, double cx = 1.0, double cy = 0.6,
                                 double rho = 0.45) {
  TapeBuilder b(2);
  const uint32_t q1 = b.var(0), q2 = b.var(1);
  const uint32_t q12 = b.op(Op::kAdd, q1, q2);
  const uint32_t x = b.op(Op::kAdd, b.op(Op::kCos, q1), b.op(Op::kCos, q12));
  const uint32_t y = b.op(Op::kAdd, b.op(Op::kSin, q1), b.op(Op::kSin, q12));
  const uint32_t norm = b.op(Op::kSqrt, b.op(Op::kAdd, b.op(Op::kSqr, x), b.op(Op::kSqr, y)));
  b.output(b.op(Op::kMul, norm, b.constant(0.5)), "util");
  b.output(b.op(Op::kSub, b.constant(r), norm), "reach");
  CompiledSpec spec;
  spec.name = "planar2r_test";
  spec.joints = {joint("q1", -180, 180), joint("q2", -180, 180)};
  spec.util_output = 0;
  const uint32_t reach = addLiteral(&spec.task, 1);
  spec.task.root = reach;
  if (with_obstacle) {
    const uint32_t dx = b.op(Op::kSub, x, b.constant(cx));
    const uint32_t dy = b.op(Op::kSub, y, b.constant(cy));
    const uint32_t d = b.op(Op::kSqrt, b.op(Op::kAdd, b.op(Op::kSqr, dx), b.op(Op::kSqr, dy)));
    b.output(b.op(Op::kSub, b.constant(rho), d), "obstacle");
    const uint32_t obstacle = addLiteral(&spec.task, 2);
    spec.task.root = addNode(&spec.task, Formula::Kind::kAnd, {reach, obstacle});
  }
  spec.tape = b.take();
  return spec;
}

}  // namespace lc::runtime::testing
