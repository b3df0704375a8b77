#pragma once
// Units and special values every library shares: pi, infinity, NaN and the conversions between
// degrees and radians (the tape, the compiled spec and the runtime work in radians; specs, robot
// files, reports and the command line speak degrees).

#include <limits>
#include <numbers>

namespace lc {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Radians per degree and degrees per radian, each rounded once.
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

/// Radians of an angle in degrees: deg * (pi / 180), one rounding after the rounded factor.
constexpr double radians(double deg) { return deg * kDegToRad; }
/// Degrees of an angle in radians: rad * (180 / pi).
constexpr double degrees(double rad) { return rad * kRadToDeg; }

/// The same conversions multiplying first, (deg * pi) / 180 and (rad * 180) / pi. They differ
/// from radians() and degrees() in the last bit for some inputs, and those bits reach outputs
/// (a spec literal's tape constant, 17-digit numbers in results.json, a 3-digit message at a
/// half degree), so the places that have always rounded this way keep doing so.
constexpr double radiansMulFirst(double deg) { return deg * kPi / 180.0; }
constexpr double degreesMulFirst(double rad) { return rad * 180.0 / kPi; }

}  // namespace lc
