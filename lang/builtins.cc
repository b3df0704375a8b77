#include "lang/builtins.h"

#include <array>

namespace lc::lang {
namespace {

// Units vocabulary (lang/value.h): an angle (q, 30deg, 0.5rad), a length (mm, from the robot
// model), a number written without a unit (degrees when it meets an angle), a plain number.
constexpr std::array<Builtin, 28> kBuiltins = {{
    {BuiltinId::kSin, "sin", 1, 1, "sin(x)", "scalar -> scalar", "all reals",
     "x an angle (a number without unit is degrees); result a plain number", "sine"},
    {BuiltinId::kCos, "cos", 1, 1, "cos(x)", "scalar -> scalar", "all reals",
     "x an angle (a number without unit is degrees); result a plain number", "cosine"},
    {BuiltinId::kTan, "tan", 1, 1, "tan(x)", "scalar -> scalar", "x not 90deg + k*180deg",
     "x an angle (a number without unit is degrees); result a plain number", "tangent"},
    {BuiltinId::kAsin, "asin", 1, 1, "asin(x)", "scalar -> scalar", "-1 <= x <= 1",
     "x a plain number; result an angle", "inverse sine, in [-90deg, 90deg]"},
    {BuiltinId::kAcos, "acos", 1, 1, "acos(x)", "scalar -> scalar", "-1 <= x <= 1",
     "x a plain number; result an angle", "inverse cosine, in [0deg, 180deg]"},
    {BuiltinId::kAtan, "atan", 1, 1, "atan(x)", "scalar -> scalar", "all reals",
     "x a plain number; result an angle", "inverse tangent, in (-90deg, 90deg)"},
    {BuiltinId::kAtan2, "atan2", 2, 2, "atan2(y, x)", "scalar, scalar -> scalar",
     "all reals (atan2(0, 0) = 0)", "y and x of the same unit, not angles; result an angle",
     "angle of the point (x, y), in (-180deg, 180deg]"},
    {BuiltinId::kSqrt, "sqrt", 1, 1, "sqrt(x)", "scalar -> scalar", "x >= 0",
     "x not an angle; result a plain number (a number without unit stays one)", "square root"},
    {BuiltinId::kExp, "exp", 1, 1, "exp(x)", "scalar -> scalar", "all reals",
     "x a plain number; result a plain number", "e to the power x"},
    {BuiltinId::kLog, "log", 1, 1, "log(x)", "scalar -> scalar", "x > 0",
     "x a plain number; result a plain number", "natural logarithm"},
    {BuiltinId::kAbs, "abs", 1, 1, "abs(x)", "scalar -> scalar", "all reals", "keeps the unit of x",
     "absolute value"},
    {BuiltinId::kMin, "min", 2, -1, "min(a, b, ...)", "scalars -> scalar", "all reals",
     "arguments of one unit, as for '+'", "smallest argument"},
    {BuiltinId::kMax, "max", 2, -1, "max(a, b, ...)", "scalars -> scalar", "all reals",
     "arguments of one unit, as for '+'", "largest argument"},
    {BuiltinId::kNorm, "norm", 1, 1, "norm(v)", "vector -> scalar", "all reals",
     "elements of one unit; result that unit", "Euclidean length sqrt(v[1]^2 + ... + v[n]^2)"},
    {BuiltinId::kDot, "dot", 2, 2, "dot(a, b)", "vector n, vector n -> scalar", "all reals",
     "as for a[1]*b[1] + ... + a[n]*b[n]", "dot product"},
    {BuiltinId::kCross, "cross", 2, 2, "cross(a, b)", "vector 3, vector 3 -> vector 3", "all reals",
     "as for the products a[i]*b[j]", "cross product"},
    {BuiltinId::kPosition, "position", 1, 1, "position(q)",
     "vector (one angle per robot joint) -> vector 3", "all reals", "angles in; lengths (mm) out",
     "forward kinematics: origin of the robot's last frame in the base frame (needs `robot`)"},
    {BuiltinId::kFrame, "frame", 2, 2, "frame(q, k)",
     "vector (one angle per robot joint), constant integer k -> 4x4 matrix", "0 <= k <= joints",
     "angles in; rotation entries plain numbers, translation column lengths (mm)",
     "homogeneous transform of frame k (0 = base, k = after joint k) (needs `robot`)"},
    {BuiltinId::kXOf, "x_of", 1, 1, "x_of(p)", "vector or 4x4 frame -> scalar", "all reals",
     "keeps the unit", "first element of a vector, or the x translation of a frame"},
    {BuiltinId::kYOf, "y_of", 1, 1, "y_of(p)", "vector or 4x4 frame -> scalar", "all reals",
     "keeps the unit", "second element of a vector, or the y translation of a frame"},
    {BuiltinId::kZOf, "z_of", 1, 1, "z_of(p)", "vector or 4x4 frame -> scalar", "all reals",
     "keeps the unit", "third element of a vector, or the z translation of a frame"},
    {BuiltinId::kRotation, "rotation", 1, 1, "rotation(F)", "4x4 frame -> 3x3 matrix", "all reals",
     "plain numbers in and out",
     "the rotation part of a frame (its upper-left 3x3): columns are the frame's x, y, z axes "
     "in the base frame"},
    {BuiltinId::kAxis, "axis", 2, 2, "axis(F, i)",
     "4x4 frame or 3x3 matrix, constant integer i -> vector 3", "1 <= i <= 3",
     "keeps the unit of the entries (plain numbers for a frame's rotation)",
     "column i of the rotation: the frame's x (1), y (2) or z (3) axis in the base frame"},
    {BuiltinId::kAngleBetween, "angle_between", 2, 2, "angle_between(u, v)",
     "vector 3, vector 3 -> scalar", "all reals (0 if u or v is zero)",
     "u and v each of one unit (any, the same for both); result an angle",
     "angle between two directions, atan2(norm(cross(u, v)), dot(u, v)), in [0deg, 180deg]"},
    {BuiltinId::kSegmentDistance, "segment_distance", 3, 3, "segment_distance(a, b, p)",
     "vector 3, vector 3, vector 3 -> scalar", "all reals",
     "points in mm: lengths or numbers (a number among lengths is mm, as for '+'); result a length",
     "distance from the point p to the segment from a to b (a == b: the distance to a)"},
    {BuiltinId::kSegmentsDistance, "segments_distance", 4, 4, "segments_distance(a, b, c, d)",
     "vector 3 (x4) -> scalar", "all reals",
     "points in mm: lengths or numbers (a number among lengths is mm, as for '+'); result a length",
     "distance between the segment a-b and the segment c-d (parallel or degenerate allowed)"},
    {BuiltinId::kMaxOverQ, "max_over_q", 1, 1, "max_over_q(e)", "scalar expression of q -> scalar",
     "the whole value of a param", "keeps the unit of e",
     "maximum of e over the task joints' limits, computed before the run (optimisation with "
     "an interval certificate)"},
    {BuiltinId::kMinOverQ, "min_over_q", 1, 1, "min_over_q(e)", "scalar expression of q -> scalar",
     "the whole value of a param", "keeps the unit of e",
     "minimum of e over the task joints' limits, as max_over_q"},
}};

}  // namespace

std::span<const Builtin> builtins() { return kBuiltins; }

const Builtin* findBuiltin(std::string_view name) {
  for (const Builtin& b : kBuiltins) {
    if (name == b.name) return &b;
  }
  return nullptr;
}

std::string arityPhrase(const Builtin& b) {
  auto count = [](int n) { return std::to_string(n) + (n == 1 ? " argument" : " arguments"); };
  if (b.max_args < 0) return "at least " + count(b.min_args);
  if (b.min_args == b.max_args) return count(b.min_args);
  return std::to_string(b.min_args) + " or " + count(b.max_args);
}

}  // namespace lc::lang
